// A number in the short form messages use ("%.6g"): the optimizers' stop
// messages name the gradient norms and steps they compare.
#ifndef CVT_COMMON_FORMATNUMBER_H
#define CVT_COMMON_FORMATNUMBER_H

#include <cstdio>
#include <string>

namespace cvt
{

inline std::string formatNumber(double value)
{
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

} // namespace cvt

#endif
