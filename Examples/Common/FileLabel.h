// A table row's label ("P-L-BFGS(20,20)") as part of a file name
// ("p_l_bfgs_20_20_"): letters and digits kept in lower case, the rest '_'.
#ifndef CVT_EXAMPLES_FILELABEL_H
#define CVT_EXAMPLES_FILELABEL_H

#include <cctype>
#include <string>

namespace cvt::examples
{

inline std::string fileLabel(const std::string& label)
{
  std::string out;
  for (char c : label)
  {
    out += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  }
  return out;
}

} // namespace cvt::examples

#endif
