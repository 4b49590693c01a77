// Negative test of the nm check (check_no_float.cmake): this object needs software floating
// point on a Cortex-M3 (__aeabi_dmul, __aeabi_i2d, ...), so the check must reject it.
#include "ztrack/math/fixed.hpp"

double ztrack_fw_m3_float_probe(int n, double x);
double ztrack_fw_m3_float_probe(int n, double x) { return ztrack::Fixed(n).to_double() * x; }
