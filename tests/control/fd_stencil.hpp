// Central finite-difference stencil of a reference, for the derivative checks.
#pragma once

#include "ztrack/reference/reference.hpp"

namespace ztrack_test {

/// Reference derivatives at t - h (m), t (o) and t + h (p).
template <class S>
struct RefStencil {
  ztrack::ReferenceDerivatives<S> m, o, p;
};

/// Evaluates r at t - h, t and t + h (statuses are not checked: analytic references).
template <class S, class Ref>
RefStencil<S> reference_stencil(const Ref& r, S t, S h) {
  RefStencil<S> st;
  r.evaluate(t - h, st.m);
  r.evaluate(t, st.o);
  r.evaluate(t + h, st.p);
  return st;
}

}  // namespace ztrack_test
