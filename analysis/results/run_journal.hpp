#pragma once
// The run journal: the durable record of an unfinished `hmco run`, kept as `OUT.h5.partial`.
//
// Why a journal and not a growing HDF5 file: HDF5 1.10 updates its metadata in place and has no
// journal, so a process killed (or a disk that fills up) in the middle of an HDF5 write can leave a
// file whose earlier, finished runs are unreadable, and a second process reading it meanwhile sees
// torn state. The journal is append-only: every finished run is one self-checking record added at
// the end, and nothing once written is ever changed. Hence
//   - a crash or a full disk can only damage the last record; the reader stops at the first record
//     whose frame or CRC-32 does not check out, and `--resume` cuts the file back to that point;
//   - reading while `hmco run` appends (`hmco summarize OUT.h5.partial`) is safe: a reader sees a
//     consistent prefix of finished runs;
//   - the HDF5 result file is written once, from the journal, when every run is in it
//     (studies/cli/run_command.cpp), and the journal is deleted only after that file is complete.
//
// Layout (little-endian):
//   header : "HMCOJRNL" u32 format_version u32 payload_bytes u32 crc32(payload) payload
//            payload = strings (u32 length + bytes) hmco_version, git_commit, command_line, shard,
//                      config_toml; then i64 runs, replicates, updates, params, agents, episodes,
//                      first_run, end_run; then u32 outputs, per output: string name, u8 per_update
//   record : "RREC" u32 kind u64 payload_bytes u32 crc32(payload) u32 0, then payload
//            kind 1 (run):      i64 run i32 status i32 n_updates i64 n_episodes i64 n_steps
//                               i32 n_skipped i32 rows, then 8 arrays, each u64 count + values:
//                               theta grad return_mean loop_episodes(i32) sigma theta_final
//                               episode_returns, then one array per scenario output of the header
//            kind 2 (progress): f64 wall_seconds i64 env_steps i32 threads i32 lanes
// The header's shape and strings lie within the study limits (engine/limits.hpp, checked by
// shape_problem in record_check.hpp) on both sides: the writer refuses a header beyond them, the
// reader a journal whose header is. Every record's size is bounded by that shape and by the bytes
// the file actually has before anything is allocated, and the scan's index grows with the records
// found, never with what the header claims, so a hostile journal can make the reader neither
// allocate beyond its own size nor read out of bounds.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/results/file_identity.hpp"
#include "analysis/results/record_check.hpp"
#include "engine/study.hpp"

namespace hmco::results {

inline constexpr char kJournalMagic[8] = {'H', 'M', 'C', 'O', 'J', 'R', 'N', 'L'};
// 2: the header lists the scenario outputs and every run record holds them (engine/scenarios/run_output.hpp);
// a format-1 journal (written before them, FORMAT.md §9) is refused with a message naming both formats.
inline constexpr std::uint32_t kJournalFormatVersion = 2;

struct JournalHeader {
  std::string hmco_version, git_commit, command_line;
  std::string shard;                // "I/N" for a shard, else empty
  std::string config_toml;          // the resolved study config
  RecordShape shape;                // dimension lengths of the study's result file
  std::int64_t first_run = 0, end_run = 0;  // the runs [first, end) this output holds
};

// Wall time and steps spent so far, appended when a run is interrupted (for the final attributes).
struct JournalProgress {
  double wall_seconds = 0;
  std::int64_t env_steps = 0;
  std::int32_t threads = 0, lanes = 0;
};

// Where the record of one run is.
struct RunOffset {
  std::int64_t run = 0;
  std::int64_t offset = 0;  // byte offset of its record
};

// What a pass over a journal found.
struct JournalScan {
  JournalHeader header;
  std::vector<RunOffset> records;     // every run record read back intact, in file order (a run at most once)
  std::int64_t runs_done = 0;         // records of finished runs read back intact
  std::int64_t env_steps = 0;         // Σ n_steps over them
  JournalProgress progress;           // the sum of the progress records
  std::int64_t valid_bytes = 0;       // the intact prefix: header + whole, valid records
  std::int64_t file_bytes = 0;
  std::string tail_problem;           // why reading stopped before the end ("" = read to the end)
};

// scan.records in run order.
std::vector<RunOffset> records_by_run(const JournalScan& scan);

// True if `path` is a regular file that starts with the journal magic (never waits on a FIFO).
bool is_journal(const std::string& path);

// Reads the whole journal. Throws FormatError (result_reader.hpp) if the file is not a regular file,
// not a journal or its header is damaged or beyond the study limits; a damaged record ends the scan
// (tail_problem says where and why).
JournalScan scan_journal(const std::string& path);

// Reads back records of runs found by scan_journal (offsets from scan.offsets) through one open
// file; FormatError if a record no longer checks out. Only records within the file's size at
// construction are read.
class JournalReader {
 public:
  JournalReader(const std::string& path, const JournalScan& scan);
  ~JournalReader();
  JournalReader(const JournalReader&) = delete;
  JournalReader& operator=(const JournalReader&) = delete;
  hmco::RunRecord read(std::int64_t offset);

 private:
  std::string path_;
  JournalHeader header_;
  int fd_ = -1;
  std::int64_t file_bytes_ = 0;
  std::vector<unsigned char> payload_;  // reused between records
};

// "" if a reader accepts `header`: its shape within the study limits (shape_problem), its runs
// [first_run, end_run) within them, every string at most limits::kMaxTextBytes; else the problem.
std::string header_problem(const JournalHeader& header);

// One record, opening the file for it (tests; loops use JournalReader).
hmco::RunRecord read_journal_record(const std::string& path, const JournalScan& scan, std::int64_t offset);

// The payload of one run record exactly as the journal frames it (kind 1 above), for carrying a
// finished run between processes (the MPI ranks of `hmco run`) in the journal's own format, and
// its decoder: bounded by `shape` before anything is allocated and checked with record_problem;
// FormatError (result_reader.hpp), naming `where`, if the bytes are not one valid record.
std::vector<unsigned char> encode_run_record(const hmco::RunRecord& record);
hmco::RunRecord decode_run_record(const unsigned char* bytes, std::size_t size, const RecordShape& shape,
                                  const std::string& where);
// The largest run payload a study of `shape` can produce (every per-run row of run_columns.hpp at its
// file length, the adapting human's trailer included): the bound a reader applies before allocating.
std::uint64_t max_run_payload(const RecordShape& shape);

// Appends records to a journal. Not thread-safe (one writer thread). Every failed write cuts the
// file back to its last whole record and poisons the writer, so what is on disk stays valid.
class JournalWriter {
 public:
  // Creates `path` (which must not exist; a symlink is never followed) and writes the header.
  // std::invalid_argument, nothing created, for a header the reader would refuse (header_problem).
  static JournalWriter create(const std::string& path, const JournalHeader& header);
  // Opens an existing journal to append, first cutting it to scan.valid_bytes.
  static JournalWriter reopen(const std::string& path, const JournalScan& scan);
  JournalWriter(JournalWriter&& other) noexcept;
  JournalWriter& operator=(JournalWriter&&) = delete;
  ~JournalWriter();

  // Appends one finished run (checked with record_problem first: std::invalid_argument if bad);
  // returns the byte offset of its record, as scan_journal would find it.
  std::int64_t append(const hmco::RunRecord& record);
  void append_progress(const JournalProgress& progress);
  // Makes every appended record durable (fdatasync).
  void sync();
  void close();                       // sync + close; throws on failure
  bool failed() const { return !failure_.empty(); }
  const std::string& path() const { return path_; }
  std::int64_t bytes() const { return bytes_; }
  // The file written (by its descriptor, so also after close()): the journal at path() is still
  // this one unless something removed or replaced it.
  const FileId& file_id() const { return id_; }

 private:
  JournalWriter(std::string path, int fd, std::int64_t bytes, RecordShape shape);
  void append_frame(std::uint32_t kind, const std::vector<unsigned char>& payload);

  std::string path_;
  int fd_ = -1;
  FileId id_;
  std::int64_t bytes_ = 0;            // end of the last whole record
  RecordShape shape_;
  std::string failure_;
};

}  // namespace hmco::results
