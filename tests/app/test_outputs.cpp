// csv_cell (app/outputs.h), the one CSV quoting of frames.csv and sweep.csv, against
// RFC 4180's rules (section 2): a field holding a comma, a double quote, CR or LF is
// enclosed in double quotes, a double quote inside it is written twice; any other field
// is written as it is.
#include <gtest/gtest.h>

#include "app/outputs.h"

using uwme::app::csv_cell;

TEST(CsvCell, PlainFieldsAreWrittenAsTheyAre) {
  EXPECT_EQ(csv_cell(""), "");
  EXPECT_EQ(csv_cell("frame_0001.png"), "frame_0001.png");
  EXPECT_EQ(csv_cell("clip.mp4 frame 3"), "clip.mp4 frame 3");
}

TEST(CsvCell, CommaQuoteCrAndLfAreQuoted) {
  EXPECT_EQ(csv_cell("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_cell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_cell("line\nbreak"), "\"line\nbreak\"");
  EXPECT_EQ(csv_cell("carriage\rreturn"), "\"carriage\rreturn\"");
  EXPECT_EQ(csv_cell("crlf\r\n"), "\"crlf\r\n\"");
}
