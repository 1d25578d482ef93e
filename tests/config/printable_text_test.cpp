#include "pneumarm/config/printable_text.hpp"

#include <gtest/gtest.h>

namespace pneumarm::config {
namespace {

TEST(PrintableText, EscapesControlCharactersOnly) {
  EXPECT_EQ(PrintableText("run\x1b[2J\tname\x7f"), "run\\x1b[2J\\x09name\\x7f");
  EXPECT_EQ(PrintableText("joint1 ok: 3 m, é"), "joint1 ok: 3 m, é");
  EXPECT_TRUE(HasControlCharacters(std::string("a\0b", 3)));
  EXPECT_TRUE(HasControlCharacters("line\nbreak"));
  EXPECT_FALSE(HasControlCharacters("plain name"));
}

}  // namespace
}  // namespace pneumarm::config
