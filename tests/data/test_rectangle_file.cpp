// Rectangle files with every quirk Cornell ships: mixed line endings, trailing spaces, NaN rows,
// empty files; and the errors (bad line count, bad token) that name the file and line.
#include <gtest/gtest.h>

#include <cmath>

#include "temp_dir.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
using testing::TempDir;

// The FileError thrown when reading `path`; fails the test when none is thrown.
FileError read_error(const std::filesystem::path& path) {
  try {
    read_rectangle_file(path);
  } catch (const FileError& e) {
    return e;
  }
  ADD_FAILURE() << "expected FileError for " << path;
  return FileError(path.string(), "none");
}
}  // namespace

TEST(RectangleFile, MixedLineEndingsTrailingSpacesIntegersAndFloats) {
  TempDir dir;
  const auto path = dir.write("pcd0001cpos.txt",
                              "283 286.999 \r\n284 315 \n313 314\t\r\n312 285.999\n"
                              "10 20\r\n30 20 \r\n30 25\n10 25");
  const RectangleFile f = read_rectangle_file(path);
  ASSERT_EQ(f.rectangles.size(), 2u);
  EXPECT_EQ(f.dropped_nan, 0);
  EXPECT_DOUBLE_EQ(f.rectangles[0].corner(0).x, 283.0);
  EXPECT_DOUBLE_EQ(f.rectangles[0].corner(0).y, 286.999);
  EXPECT_DOUBLE_EQ(f.rectangles[0].corner(3).y, 285.999);
  EXPECT_DOUBLE_EQ(f.rectangles[1].opening(), 20.0);
  EXPECT_DOUBLE_EQ(f.rectangles[1].jaw(), 5.0);
}

TEST(RectangleFile, NanRectangleIsDroppedWholeAndCounted) {
  TempDir dir;
  const auto path = dir.write("r.txt",
                              "1 1 \n5 1 \n5 3 \n1 3\n"
                              "NaN NaN \r\n256 313 \r\n277 313 \r\nNaN NaN\r\n"
                              "2 2\n6 2\n6 nan\n2 4\n"
                              "7 7\n9 7\n9 8\n7 8\n");
  const RectangleFile f = read_rectangle_file(path);
  ASSERT_EQ(f.rectangles.size(), 2u);
  EXPECT_EQ(f.dropped_nan, 2);
  EXPECT_DOUBLE_EQ(f.rectangles[1].corner(0).x, 7.0);
}

TEST(RectangleFile, EmptyAndBlankFilesAreValid) {
  TempDir dir;
  EXPECT_TRUE(read_rectangle_file(dir.write("a.txt", "")).rectangles.empty());
  const RectangleFile blank = read_rectangle_file(dir.write("b.txt", "\r\n \n"));
  EXPECT_TRUE(blank.rectangles.empty());
  EXPECT_EQ(blank.dropped_nan, 0);
}

TEST(RectangleFile, LineCountNotAMultipleOfFourNamesFileAndLine) {
  TempDir dir;
  const auto path = dir.write("pcd0002cneg.txt", "1 1\r\n5 1\r\n5 3\r\n1 3\r\n8 8\r\n9 9\r\n");
  const FileError e = read_error(path);
  EXPECT_EQ(e.path(), path.string());
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(std::string(e.what()).find("pcd0002cneg.txt:5:"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("multiple of 4"), std::string::npos) << e.what();
}

TEST(RectangleFile, BadTokensNameFileAndLine) {
  TempDir dir;
  const FileError word = read_error(dir.write("w.txt", "1 1\n5 1\n5 x3\n1 3\n"));
  EXPECT_EQ(word.line(), 3);
  EXPECT_NE(std::string(word.what()).find("\"x3\""), std::string::npos) << word.what();
  const FileError three = read_error(dir.write("t.txt", "1 1\n5 1 2\n5 3\n1 3\n"));
  EXPECT_EQ(three.line(), 2);
  const FileError one = read_error(dir.write("o.txt", "\n1 1\n5\n5 3\n1 3\n"));
  EXPECT_EQ(one.line(), 3);  // blank lines still count in line numbers
  EXPECT_EQ(read_error(dir.write("i.txt", "1 1\n5 1\n5 3\n1 inf\n")).line(), 4);
  const FileError far = read_error(dir.write("f.txt", "1 1\n5 1\n5 3\n1 3e45\n"));
  EXPECT_EQ(far.line(), 4);  // (fuzz_rectangle_file's finding)
  EXPECT_NE(std::string(far.what()).find("3e45 is no pixel position"), std::string::npos)
      << far.what();
  const FileError missing = read_error(dir.path() / "absent.txt");
  EXPECT_NE(std::string(missing.what()).find("absent.txt"), std::string::npos);
}

TEST(RectangleFile, WrittenFilesReadBackInCornellFormat) {
  TempDir dir;
  const std::vector<grasp::GraspRectangle> rects = {
      grasp::Grasp{{100.25, 80.5}, 0.3, 40, 15}.as_rectangle(),
      grasp::Grasp{{300, 200}, -1.2, 25, 12}.as_rectangle()};
  const auto path = dir.path() / "pcd0003cpos.txt";
  write_rectangle_file(path, rects);
  const RectangleFile back = read_rectangle_file(path);
  ASSERT_EQ(back.rectangles.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i)
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(back.rectangles[i].corner(k).x, rects[i].corner(k).x, 5e-4);
      EXPECT_NEAR(back.rectangles[i].corner(k).y, rects[i].corner(k).y, 5e-4);
    }
  std::ifstream in(path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first.back(), '\r');            // CRLF
  EXPECT_EQ(first[first.size() - 2], ' ');  // trailing space as in Cornell
}

}  // namespace vqgrasp::data
