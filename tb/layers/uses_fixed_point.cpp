// Compiled as a kernel-free source must be (util/kernel_free.h forced first): the fixed-point
// datatypes are allowed.
#include "datapath/number_format.h"

double quantise(double x) {
  sc_dt::sc_fix word(16, 4, sc_dt::SC_RND, sc_dt::SC_SAT);
  word = x;
  return word.to_double();
}
