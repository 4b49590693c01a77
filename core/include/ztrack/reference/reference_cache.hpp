// A Reference that remembers one evaluation: the midpoint discretisation evaluates x_r at
// the next sample time t_{k+1} for the interval mean of its feed-forward, and the next
// control step evaluates x_r at that same t_{k+1} again. evaluate_and_keep() stores the
// result; evaluate() at exactly that time returns it instead of evaluating twice (a CC
// trajectory sample costs ~600 instructions on the Cortex-M4F). Any other time is passed
// through to the underlying reference, so the answers are those of the reference.
#pragma once

#include "ztrack/reference/reference.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace reference {

/// Reference adapter over Ref with a one-entry cache keyed by the exact evaluation time.
template <class S, class Ref>
class ReferenceCache {
 public:
  /// Wraps ref (kept by pointer) and forgets the kept evaluation.
  void reset(const Ref* ref) {
    ref_ = ref;
    valid_ = false;
  }
  /// x_r(t_s) and its derivatives (the Reference interface): the kept evaluation if t_s equals its
  /// time exactly, else ref.evaluate(t_s). NotReady before reset() with a reference.
  Status evaluate(S t_s, ReferenceDerivatives<S>& out) const {
    if (valid_ && t_s == t_s_) {
      out = d_;
      return status_;
    }
    if (ref_ == nullptr) return Status::NotReady;
    return ref_->evaluate(t_s, out);
  }
  /// evaluate(t_s), keeping the result for the next evaluate() at t_s.
  Status evaluate_and_keep(S t_s, ReferenceDerivatives<S>& out) {
    status_ = evaluate(t_s, out);
    d_ = out;
    t_s_ = t_s;
    valid_ = ref_ != nullptr;
    return status_;
  }

 private:
  const Ref* ref_{nullptr};
  bool valid_{false};
  S t_s_{};
  ReferenceDerivatives<S> d_{};
  Status status_{Status::NotReady};
};

}  // namespace reference
}  // namespace ztrack
