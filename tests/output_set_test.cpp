// tune's output set (issue 11): committed as a unit, the previous set replaced whole (no stale
// gains.json), other directories refused before any work, garbage of killed runs cleaned.

#include "dobtc/output_set.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "dobtc/errors.hpp"

namespace dobtc {
namespace {

namespace fs = std::filesystem;

class OutputSets : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / ("dobtc-set-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    dir_ = (root_ / "run").string();
  }
  void TearDown() override { fs::remove_all(root_); }
  static std::set<std::string> Names(const std::string& d) {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(d)) out.insert(e.path().filename().string());
    return out;
  }
  static std::string Read(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static std::string ErrorOf(const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path root_;
  std::string dir_;
};

TEST_F(OutputSets, ASecondCommitReplacesTheWholeSetLeavingNoStaleFile) {
  {
    OutputSet set(dir_, "--out");
    set.Begin(false);
    std::ofstream(set.StagingPath("journal.txt")) << "j1";
    set.Commit({{"summary.json", "s1"}, {"gains.json", "g1"}, {"history.csv", "h1"}});
  }
  EXPECT_EQ(Names(dir_), (std::set<std::string>{"gains.json", "history.csv", "journal.txt",
                                                "summary.json"}));
  {
    // The rerun finds no feasible point: no gains.json, and the old one must not survive.
    OutputSet set(dir_, "--out");
    set.Begin(false);
    std::ofstream(set.StagingPath("journal.txt")) << "j2";
    set.Commit({{"summary.json", "s2"}, {"history.csv", "h2"}});
  }
  EXPECT_EQ(Names(dir_), (std::set<std::string>{"history.csv", "journal.txt", "summary.json"}));
  EXPECT_EQ(Read(dir_ + "/summary.json"), "s2");
  EXPECT_EQ(Read(dir_ + "/journal.txt"), "j2");
  EXPECT_EQ(Names(root_.string()), (std::set<std::string>{"run"}));  // no staging left
}

TEST_F(OutputSets, UntilTheCommitTheOldSetIsUntouched) {
  {
    OutputSet set(dir_, "--out");
    set.Begin(false);
    set.Commit({{"summary.json", "s1"}});
  }
  OutputSet set(dir_, "--out");
  set.Begin(false);
  std::ofstream(set.StagingPath("history.csv")) << "live";
  EXPECT_EQ(Names(dir_), (std::set<std::string>{"summary.json"}));
  EXPECT_EQ(Read(dir_ + "/summary.json"), "s1");
  EXPECT_TRUE(fs::exists(dir_ + ".partial/history.csv"));
}

TEST_F(OutputSets, ADirectoryWithOtherFilesIsRefusedBeforeAnyWork) {
  fs::create_directories(dir_);
  std::ofstream(dir_ + "/thesis.tex") << "precious";
  EXPECT_NE(ErrorOf([&] { OutputSet set(dir_, "--out"); })
                .find(dir_ + ": --out: holds 'thesis.tex', so it is not a dobtc tune output"),
            std::string::npos);
  std::ofstream(root_ / "file") << "x";
  EXPECT_EQ(ErrorOf([&] { OutputSet set((root_ / "file").string(), "--out"); }),
            (root_ / "file").string() + ": --out: exists and is not a directory");
  EXPECT_NE(ErrorOf([&] { OutputSet set((root_ / "file" / "sub").string(), "--out"); })
                .find("is not a directory"),
            std::string::npos);
  EXPECT_EQ(Read(dir_ + "/thesis.tex"), "precious");
}

TEST_F(OutputSets, AnotherLiveRunOnTheSameDirectoryIsRefused) {
  OutputSet first(dir_, "--out");
  first.Begin(false);
  EXPECT_NE(ErrorOf([&] { OutputSet second(dir_, "--out"); }).find("another dobtc tune"),
            std::string::npos);
}

TEST_F(OutputSets, GarbageOfAKillBetweenSwapAndCleanupIsRemoved) {
  // After the swap the old set sits at DIR.partial, marked .obsolete; a kill leaves it there.
  fs::create_directories(dir_ + ".partial");
  std::ofstream(dir_ + ".partial/.obsolete");
  std::ofstream(dir_ + ".partial/journal.txt") << "old";
  fs::create_directories(dir_);
  std::ofstream(dir_ + "/summary.json.tmp.999999999");  // not a live pid
  OutputSet set(dir_, "--out");
  EXPECT_FALSE(fs::exists(dir_ + ".partial"));
  EXPECT_FALSE(fs::exists(dir_ + "/summary.json.tmp.999999999"));
  EXPECT_EQ(set.ResumableJournal(), "");
}

TEST_F(OutputSets, AKilledRunsStagingJournalIsResumable) {
  {
    OutputSet set(dir_, "--out");
    set.Begin(false);
    std::ofstream(set.StagingPath("journal.txt")) << "partial";
  }  // "killed": no commit, the lock released with the process
  OutputSet again(dir_, "--resume");
  EXPECT_EQ(again.ResumableJournal(), again.Staging() + "/journal.txt");
  again.Begin(true);
  EXPECT_EQ(Read(again.StagingPath("journal.txt")), "partial");
  again.Commit({{"summary.json", "s"}});
  EXPECT_EQ(Read(dir_ + "/journal.txt"), "partial");
  // A committed run resumes from its own journal (copied into a fresh staging directory).
  OutputSet third(dir_, "--resume");
  EXPECT_EQ(third.ResumableJournal(), third.Dir() + "/journal.txt");
  third.Begin(true);
  EXPECT_EQ(Read(third.StagingPath("journal.txt")), "partial");
}

}  // namespace
}  // namespace dobtc
