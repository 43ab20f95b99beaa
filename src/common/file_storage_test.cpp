// openFileStorageForReading: a valid file opens; every failure is one sarpd::Error naming the
// file; the inputs that crash OpenCV 4.6's parser are refused before it sees them, and every
// prefix of a valid file (a file cut short on disk or on the wire) opens or is refused, never
// crashes.

#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/common/file_storage.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd {
namespace {

namespace fs = std::filesystem;
using sarpd::testing::errorOf;
using sarpd::testing::writeText;

// Every construct of OpenCV's XML that sarpd's files use: declaration, attributes, a matrix,
// a comment, a string, a sequence and a map.
const std::string kValidXml = R"(<?xml version="1.0"?>
<opencv_storage>
<frame_count>12</frame_count>
<K type_id="opencv-matrix">
  <rows>2</rows>
  <cols>2</cols>
  <dt>d</dt>
  <data>
    1. 2. 3. 4.</data></K>
<!-- a comment -->
<name>"abc"</name>
<seq>
  <_>1</_><_>2</_></seq>
<map><a>1</a></map>
</opencv_storage>
)";

const std::string kValidYaml = R"(%YAML:1.0
---
frame_count: 12
K: !!opencv-matrix
   rows: 2
   cols: 2
   dt: d
   data: [ 1., 2., 3., 4. ]
name: "a=b"
seq: [ 1, 2 ]
map:
   a: 1
)";

TEST(FileStorage, OpensAValidFileOfEitherSyntax) {
  const fs::path dir = sarpd::testing::testDirectory();
  for (const auto& [name, text] :
       {std::pair{"a.xml", kValidXml}, std::pair{"a.yaml", kValidYaml}}) {
    cv::FileStorage storage = openFileStorageForReading(writeText(dir / name, text));
    EXPECT_EQ(static_cast<int>(storage["frame_count"]), 12) << name;
    cv::Mat K;
    storage["K"] >> K;
    EXPECT_EQ(K.at<double>(1, 0), 3.0) << name;
  }
}

TEST(FileStorage, NamesTheFileWhenItIsMissingEmptyOrMalformed) {
  const fs::path dir = sarpd::testing::testDirectory();
  EXPECT_EQ(errorOf([&] { (void)openFileStorageForReading(dir / "none.xml"); }),
            (dir / "none.xml").string() + ": cannot open file (no such file)");
  const fs::path empty = writeText(dir / "empty.xml", "");
  EXPECT_EQ(errorOf([&] { (void)openFileStorageForReading(empty); }),
            empty.string() + ": empty file");
  const fs::path bad =
      writeText(dir / "bad.xml", "<?xml version=\"1.0\"?>\n<opencv_storage>\n<a>1</b>\n");
  const std::string error = errorOf([&] { (void)openFileStorageForReading(bad); });
  EXPECT_EQ(error.rfind(bad.string() + ": malformed OpenCV FileStorage file: ", 0), 0U) << error;
}

TEST(FileStorage, RefusesWhatCrashesOpenCvsParserWithTheReason) {
  // Each of these made OpenCV 4.6 dereference a null pointer (fuzz/tooltrack_files found the
  // first three; the fourth is a valid file cut short, found by the prefix test below; the last
  // two are fuzz/opencv_calibration's finding and the same in a file's body).
  const std::string ends_in_tag =
      "malformed XML: the file ends inside a tag, after an attribute's '='";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {std::string("<?xml version=\"1.0\"?>\n<opencv_storage>\n<a>1") + '\0' + "</a>",
       "not a text file (a NUL byte at offset 43)"},
      {"<?xml s=", ends_in_tag},
      {"\x01<?xml?><o i=", ends_in_tag},
      {"<?xml version=\"1.0\"?>\n<opencv_storage>\n<K type_id=  \n\t", ends_in_tag},
      // fuzz/opencv_calibration (a CI run's 20 s): a lone carriage return after an '='.
      {"<?xml v=\r\r\"op0e",
       "malformed XML: a carriage return without a line feed after the '=' at offset 7"},
      {"<?xml version=\"1.0\"?>\n<opencv_storage>\n<a type_id= \r\"x\">1</a></opencv_storage>",
       "malformed XML: a carriage return without a line feed after the '=' at offset 49"},
      // fuzz/opencv_calibration (CI's 20 s, 2026-12-24): the same after a CRLF.
      {std::string("<?xml v=\r\n\r\r\r\rc\r l\r\r"),
       "malformed XML: a carriage return without a line feed after the '=' at offset 7"},
      // fuzz/opencv_calibration (a CI run's 20 s): OpenCV's YAML parser never returned.
      {"%YAML:1.0\n---\n!m\n   owt: d\nD1:-'!op8.62\n",
       "malformed YAML: a tag ('!') at the start of line 3, outside any key"},
      {"%YAML:1.0\n---\n!m\n a: d\nD: -x\n",
       "malformed YAML: a tag ('!') at the start of line 3, outside any key"},
  };
  const fs::path dir = sarpd::testing::testDirectory();
  for (const auto& [text, reason] : cases) {
    EXPECT_EQ(crashesOpenCvParser(text), reason);
    const fs::path file = writeText(dir / "crash.xml", text);
    EXPECT_EQ(errorOf([&] { (void)openFileStorageForReading(file); }),
              file.string() + ": " + reason);
  }
}

TEST(FileStorage, AnEqualsSignOutsideATagIsNotRefused) {
  EXPECT_EQ(crashesOpenCvParser(kValidXml), std::nullopt);
  EXPECT_EQ(crashesOpenCvParser(kValidYaml), std::nullopt);
  EXPECT_EQ(crashesOpenCvParser("%YAML:1.0\n---\nbase64: YWJjZA=="), std::nullopt);
  // Tags after a key, as OpenCV writes them, are not refused.
  EXPECT_EQ(crashesOpenCvParser("%YAML:1.0\n---\nM: !!opencv-matrix\n   rows: 1\n"), std::nullopt);
  EXPECT_EQ(crashesOpenCvParser("<?xml version=\"1.0\"?>\n<a>x</a> y="), std::nullopt);
  // CRLF line ends, and an '=' before a CRLF, are a file from Windows, not a crash.
  EXPECT_EQ(crashesOpenCvParser("<?xml version=\"1.0\"?>\r\n<a b=\r\n\"x\">1</a>\r\n"),
            std::nullopt);
}

TEST(FileStorage, AParserHangNoRuleNamesIsAnErrorAfterTheTimeLimit) {
  // fuzz/opencv_calibration (make test-fuzz on a fresh clone, 2026-12-24): OpenCV 4.6's YAML
  // parser never returned on this file, which no rule of crashesOpenCvParser names ('---' and a
  // key on one line, bytes above 0x7f after 'dt:'). The trial parse in a child process ends it.
  const std::string text =
      std::string(
          "%YAML:1.0\n"
          "---h: 4\n"
          "boa-d_Height: 11\n"
          "square_Size: 1.5000000000000000e+00\n"
          "FixAspectRatio: 1.\n"
          "flagValue: 6\n"
          "M1: !!opencv-matrix\n"
          "   rows: 3\n"
          "   cols: 3\n"
          "   dt: ") +
      std::string(9, '\x89') +
      "96877184e-01, ,3.31674532868, -4.7201323534539453e+03, 0., 8.6240215746974980e+02, "
      "2.701231460571280. ]\n";
  ASSERT_EQ(crashesOpenCvParser(text), std::nullopt);
  const fs::path file = writeText(sarpd::testing::testDirectory() / "hang.yaml", text);
  EXPECT_EQ(errorOf([&] { (void)openFileStorageForReading(file); }),
            file.string() +
                ": malformed OpenCV FileStorage file: OpenCV's parser did not finish on it (ran "
                "past " +
                fmt::format("{:g}", fileStorageParseTimeLimit(text.size())) +
                " s); it loops for ever on some malformed files");
}

// A file cut short anywhere (a copy that stopped, a full disk) must give an error, not a crash:
// this is the test that found the fourth case above.
TEST(FileStorage, EveryPrefixOfAValidFileOpensOrIsRefusedNeverCrashes) {
  const fs::path dir = sarpd::testing::testDirectory();
  for (const auto& [name, text] :
       {std::pair{"cut.xml", kValidXml}, std::pair{"cut.yaml", kValidYaml}}) {
    std::size_t refused = 0;
    for (std::size_t n = 1; n <= text.size(); ++n) {
      const fs::path file = writeText(dir / name, text.substr(0, n));
      try {
        (void)openFileStorageForReading(file);
      } catch (const Error&) {
        ++refused;  // the one error type every reader expects
      }
    }
    // Some prefixes are malformed; the whole file is not.
    EXPECT_GT(refused, 0U) << name;
    EXPECT_LT(refused, text.size()) << name;
  }
}

}  // namespace
}  // namespace sarpd
