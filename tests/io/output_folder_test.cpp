// Outputs that lose nothing: two writers into one folder, a target swapped while a command ran,
// cleanup of only our own temporaries, files made exclusively, messages that name the target.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "base/error.hpp"
#include "engine/core/printable_text.hpp"
#include "io/output_folder.hpp"
#include "tests/support/scratch_root.hpp"

using namespace beamgrasp;
namespace fs = std::filesystem;

namespace {

const test_support::ScratchRoot& scratch() {
  static const test_support::ScratchRoot root("beamgrasp-output-test-");
  return root;
}

const fs::path& test_root() { return scratch().dir(); }

fs::path fresh_dir(const std::string& name) { return scratch().fresh(name); }

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

std::string read(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

// X3: the first writer is delayed in its rename while a second one commits; the first then finds
// the folder there, exchanges with it and lands (the later writer wins, nothing half-written).
TEST(OutputFolder, ALaterWriterExchangesWithTheFolderAnotherWriterPutThere) {
  const fs::path dir = fresh_dir("race");
  const fs::path target = dir / "out";
  io::OutputFolder first(target, {"model.json"});
  io::OutputFolder second(target, {"model.json"});
  write(first.path() / "model.json", "first");
  write(second.path() / "model.json", "second");
  second.commit();
  EXPECT_EQ(read(target / "model.json"), "second");
  first.commit();
  EXPECT_EQ(read(target / "model.json"), "first");
  // Only the landed folder is left: no temporary, no marker in the output.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"out"});
  EXPECT_FALSE(fs::exists(target / ".beamgrasp-temporary"));
}

// What appeared at the target while the command ran is not ours: refused, and left as it is.
TEST(OutputFolder, ATargetReplacedByAUsersFileWhileTheCommandRanIsNotReplaced) {
  const fs::path dir = fresh_dir("swapped");
  const fs::path target = dir / "out";
  io::OutputFolder folder(target, {"model.json"});
  write(folder.path() / "model.json", "ours");
  write(target, "the user's file");
  try {
    folder.commit();
    FAIL() << "committed over a user's file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("was replaced while this command ran"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(target), "the user's file");
}

// W1: the cleanup removes a killed run's temporary (our marker, its process gone) and nothing
// else: not a user's "NAME.old-N" or "NAME.tmp-N", not a hidden folder of our shape without it.
TEST(OutputFolder, TheCleanupRemovesOnlyOurOwnTemporaries) {
  const fs::path dir = fresh_dir("cleanup");
  fs::create_directories(dir / "res.old-999999");
  write(dir / "res.old-999999" / "notes.txt", "data");
  write(dir / "res.tmp-888888", "x");
  fs::create_directories(dir / ".res.tmp-999999-AbCdEf");
  write(dir / ".res.tmp-999999-AbCdEf" / "notes.txt", "mine");
  fs::create_directories(dir / ".res.tmp-999997-GhIjKl");
  write(dir / ".res.tmp-999997-GhIjKl" / ".beamgrasp-temporary", "999997");
  write(dir / ".res.tmp-999996-MnOpQr", "a killed write_file_atomically's");
  io::remove_stale_temporaries(dir / "res");
  EXPECT_EQ(read(dir / "res.old-999999" / "notes.txt"), "data");
  EXPECT_EQ(read(dir / "res.tmp-888888"), "x");
  EXPECT_EQ(read(dir / ".res.tmp-999999-AbCdEf" / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(dir / ".res.tmp-999997-GhIjKl"));
  EXPECT_FALSE(fs::exists(dir / ".res.tmp-999996-MnOpQr"));
}

// W2: the temporary is made exclusively; a link planted beside the target is never written through.
TEST(OutputFolder, AnOutputFileIsWrittenThroughAnExclusiveTemporary) {
  const fs::path dir = fresh_dir("exclusive");
  write(dir / "victim", "precious");
  for (int pid = ::getpid(); pid < ::getpid() + 50; ++pid) {
    fs::create_symlink(dir / "victim", dir / ("cal.json.tmp-" + std::to_string(pid)));
    fs::create_symlink(dir / "victim", dir / (".cal.json.tmp-" + std::to_string(pid)));
  }
  io::write_file_atomically(dir / "cal.json", "{}\n");
  EXPECT_EQ(read(dir / "victim"), "precious");
  EXPECT_EQ(read(dir / "cal.json"), "{}\n");
  EXPECT_FALSE(fs::is_symlink(dir / "cal.json"));
  // A link at the target itself is replaced by the file, its target untouched.
  fs::create_symlink(dir / "victim", dir / "linked.json");
  io::write_file_atomically(dir / "linked.json", "new");
  EXPECT_FALSE(fs::is_symlink(dir / "linked.json"));
  EXPECT_EQ(read(dir / "victim"), "precious");
}

// W3: an output never replaces, or holds, the command's input.
TEST(OutputFolder, AnOutputThatHoldsTheInputIsRefusedBeforeAnyWork) {
  const fs::path dir = fresh_dir("input");
  fs::create_directories(dir / "R" / "capture");
  write(dir / "R" / "grasp.json", "{}");
  EXPECT_THROW(io::OutputFolder::check_target(dir / "R", {"grasp.json"}, {dir / "R" / "capture"}), InputError);
  EXPECT_THROW(io::OutputFolder::check_target(dir / "R" / "capture", {"grasp.json"}, {dir / "R" / "capture"}),
               InputError);
  EXPECT_NO_THROW(io::OutputFolder::check_target(dir / "R", {"grasp.json"}, {dir / "elsewhere"}));
  EXPECT_THROW(io::check_output_file(dir / "R" / "grasp.json", {dir / "R" / "grasp.json"}), InputError);
  EXPECT_TRUE(fs::exists(dir / "R" / "capture"));
}

// U9, X1: a failed write names the file where it would land (not the hidden temporary) and why.
TEST(OutputFolder, AWriteThatFailsNamesTheTargetAndTheReason) {
  const fs::path dir = fresh_dir("names");
  io::OutputFolder folder(dir / "out", {"model.json"});
  EXPECT_EQ(io::shown_path(folder.path() / "model.ply"), (dir / "out" / "model.ply").string());
  fs::create_directories(folder.path() / "model.ply");  // a folder where the file must go
  try {
    io::write_file_atomically(folder.path() / "model.ply", "x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), (dir / "out" / "model.ply").string());
  }
  const std::string name(256, 'a');
  EXPECT_THROW(io::OutputFolder::check_target(dir / name, {"model.json"}), InputError);
  EXPECT_THROW(io::OutputFolder::check_target("/dev/null/x", {"model.json"}), InputError);
}

// U4, U1: input text reaches a terminal escaped and capped.
TEST(PrintableText, ControlCharactersAndBadBytesAreEscapedAndLongTextCapped) {
  EXPECT_EQ(printable("../\x1b[31mX\nerror: fake"), "../\\x1b[31mX\\nerror: fake");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("caf\xc3\xa9"), "caf\xc3\xa9");     // UTF-8 passes
  EXPECT_EQ(printable("caf\xe9"), "caf\\xe9");             // Latin-1 does not
  EXPECT_EQ(printable("\xc2\x9b" "2J"), "\\xc2\\x9b2J");   // a C1 control (CSI)
  const std::string huge(50'000'000, 'x');
  const std::string shown = printable(huge);
  EXPECT_LT(shown.size(), 1100u);
  EXPECT_NE(shown.find("50000000 bytes in all"), std::string::npos);
  EXPECT_EQ(number_text(1e300), "1e+300");
}
