// Expects a call to throw a given cvt exception whose message names the
// problem (contains `text`).
#ifndef CVT_TESTING_EXPECTERROR_H
#define CVT_TESTING_EXPECTERROR_H

#include <gtest/gtest.h>

#include <string>

namespace cvt::testing
{

template <typename Error, typename Make>
void expectErrorContaining(Make&& make, const std::string& text)
{
  try
  {
    make();
    ADD_FAILURE() << "no error, expected one containing '" << text << "'";
  }
  catch (const Error& e)
  {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

} // namespace cvt::testing

#endif
