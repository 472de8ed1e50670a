#pragma once
/// \file output_set.hpp
/// A set of output files committed as a unit (tune's DIR/{gains.json, summary.json,
/// history.csv, journal.txt}): a reader, or a kill at any moment, sees either the previous
/// complete set or the new complete set, never a mix, never a stale file of the previous run
/// beside the new ones, never a temp file.
///
/// How: the run works in a private staging directory `DIR.partial` beside DIR (the journal and
/// the live history.csv grow there while the search runs; `lock` in it is flock'ed by the
/// running process). Commit writes the remaining files into it and swaps it with DIR in one
/// renameat2(RENAME_EXCHANGE) (a plain rename when DIR is new), then deletes the old set, now at
/// `DIR.partial`, which was marked `.obsolete` beforehand so that a kill between the swap and the
/// delete leaves it recognisable as garbage. The next run on DIR removes garbage (an obsolete or
/// unlocked staging directory, `*.tmp.<pid>` files of dead processes, a stray `.obsolete`) or,
/// with --resume, continues from the staging directory's journal.
///
/// DIR must be new, empty, or a previous output set (only the names above): the swap would
/// otherwise take a user's other files with it. Checked before the search (InputError).

#include <map>
#include <string>
#include <vector>

namespace dobtc {

class OutputSet {
 public:
  /// The files a committed set may hold (besides `.obsolete` and `*.tmp.<pid>` transients).
  static const std::vector<std::string>& KnownNames();

  /// Validates DIR (`what` names the option in messages, e.g. "--out") and its staging
  /// directory; throws InputError naming the path when DIR exists as something else, holds
  /// other files, is not writable, or another live process is writing it. Removes garbage.
  OutputSet(const std::string& dir, const std::string& what);
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  const std::string& Dir() const { return dir_; }
  const std::string& Staging() const { return staging_; }

  /// The journal to resume from: DIR.partial/journal.txt if a killed run left one, else
  /// DIR/journal.txt of a committed (e.g. interrupted) run, else "".
  std::string ResumableJournal() const;

  /// Creates a fresh staging directory (removing an old one) and locks it. With `keep_journal`,
  /// an existing staging journal is kept, or DIR/journal.txt copied in, for --resume.
  void Begin(bool keep_journal);
  /// Path of `name` inside the staging directory.
  std::string StagingPath(const std::string& name) const;

  /// Writes `files` (name -> content) into the staging directory, fsyncs them with everything
  /// already there, and swaps the set into DIR. Files of the staging directory not in `files`
  /// (the journal) are part of the set too.
  void Commit(const std::map<std::string, std::string>& files);

 private:
  void Lock();
  void Unlock();

  std::string dir_, staging_, what_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

}  // namespace dobtc
