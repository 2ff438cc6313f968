// Text at the boundaries (base/exceptions.h): which values are text a
// scene may hold, and what a message may echo to a terminal.
#include <cello/base/exceptions.h>

#include <gtest/gtest.h>

#include <string>

using namespace cello;

TEST (Text, UTF8AndPlainTextAreText)
{
  EXPECT_EQ (text_problem (""), "");
  EXPECT_EQ (text_problem ("aggregation of 36 cells"), "");
  EXPECT_EQ (text_problem ("µm, Hénon, 細胞, 🦠"), "");
  EXPECT_EQ (text_problem ("a\ttab"), "");
}

TEST (Text, EveryKindOfBadByteIsNamedWithItsPlace)
{
  // A Latin-1 é, a lone continuation byte, a truncated sequence, an
  // overlong encoding of '/', a UTF-16 surrogate, a code point beyond
  // U+10FFFF, and the bytes UTF-8 never uses.
  EXPECT_EQ (text_problem ("H\xE9non"), "byte 0xE9 at byte 1 is not UTF-8");
  EXPECT_EQ (text_problem ("a\x80"), "byte 0x80 at byte 1 is not UTF-8");
  EXPECT_EQ (text_problem ("ab\xE2\x82"), "byte 0xE2 at byte 2 is not UTF-8");
  EXPECT_EQ (text_problem ("\xC0\xAF"), "byte 0xC0 at byte 0 is not UTF-8");
  EXPECT_EQ (text_problem ("\xE0\x80\xAF"), "byte 0xE0 at byte 0 is not UTF-8");
  EXPECT_EQ (text_problem ("\xED\xA0\x80"), "byte 0xED at byte 0 is not UTF-8");
  EXPECT_EQ (text_problem ("\xF4\x90\x80\x80"),
             "byte 0xF4 at byte 0 is not UTF-8");
  EXPECT_EQ (text_problem ("\xFF"), "byte 0xFF at byte 0 is not UTF-8");
  EXPECT_EQ (text_problem ("\x1B[31mred"), "control character 0x1B at byte 0");
  EXPECT_EQ (text_problem ("line\nbreak"), "control character 0x0A at byte 4");
  EXPECT_EQ (text_problem (std::string ("nul\0", 4)),
             "control character 0x00 at byte 3");
  EXPECT_EQ (text_problem ("del\x7F"), "control character 0x7F at byte 3");
}

TEST (Text, PrintableEscapesWhatATerminalWouldObey)
{
  EXPECT_EQ (printable ("plain µm 細胞"), "plain µm 細胞");
  EXPECT_EQ (printable ("two\nlines\ttabbed"), "two\nlines\ttabbed");
  EXPECT_EQ (printable ("\x1B[2J\x07"), "\\x1B[2J\\x07");
  EXPECT_EQ (printable ("H\xE9non"), "H\\xE9non");
  // Every byte of the result is printable text again.
  std::string all;
  for (int b = 0; b < 256; ++b)
    all += static_cast<char> (b);
  EXPECT_EQ (text_problem (printable (all)).find ("not UTF-8"),
             std::string::npos);
  for (const char c : printable (all))
    EXPECT_TRUE (c == '\n' || c == '\t' ||
                 static_cast<unsigned char> (c) >= 0x20);
}

TEST (Text, AbbreviatedValuesAreEscapedToo)
{
  EXPECT_EQ (abbreviated ("\x1B]0;title\x07"), "\\x1B]0;title\\x07");
  const std::string long_one = std::string (200, 'a') + "\x1B";
  EXPECT_EQ (abbreviated (long_one).find ('\x1B'), std::string::npos);
}
