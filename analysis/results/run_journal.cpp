#include "analysis/results/run_journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <unordered_set>
#include <stdexcept>
#include <system_error>

#include "analysis/results/fault_injection.hpp"
#include "analysis/results/file_checksum.hpp"
#include "analysis/results/input_file.hpp"
#include "analysis/results/result_reader.hpp"
#include "engine/limits.hpp"
#include "analysis/results/run_columns.hpp"

namespace hmco::results {
namespace {

constexpr char kRecordMagic[4] = {'R', 'R', 'E', 'C'};
constexpr std::size_t kFrameBytes = 24;                  // magic, kind, length, crc, reserved
constexpr std::uint32_t kKindRun = 1, kKindProgress = 2;
constexpr int kHeaderStrings = 5;  // hmco_version, git_commit, command_line, shard, config_toml
constexpr int kHeaderNumbers = 8;  // the shape, first_run, end_run
// Every header string is at most limits::kMaxTextBytes (header_problem); then the scenario outputs:
// u32 count, per output its name (≤ kMaxNameLength) and u8 per_update.
constexpr std::uint64_t kMaxHeaderPayload =
    kHeaderStrings * (4 + static_cast<std::uint64_t>(limits::kMaxTextBytes)) + 8 * kHeaderNumbers + 4 +
    kMaxOutputs * (4 + static_cast<std::uint64_t>(limits::kMaxNameLength) + 1);
constexpr std::size_t kRunFixedBytes = 40;
constexpr std::size_t kProgressBytes = 24;
// After the fixed part, a run payload holds every row column of analysis/results/run_columns.hpp as
// `u64 count` + values, then every scenario output of the header (RecordShape::outputs) the same
// way (count 0: the run lacks it): payload_bytes() sums them from those lists.
constexpr std::size_t kCountBytes = 8;

// The bytes of a run payload whose row columns hold `length(column)` values each and whose outputs
// `output_length(o)`.
template <class Length, class OutputLength>
std::uint64_t payload_bytes(const RunRecord& r, std::size_t outputs, Length&& length, OutputLength&& output_length) {
  RunRecord& record = const_cast<RunRecord&>(r);  // the columns' accessors take a mutable record; read only
  std::uint64_t bytes = kRunFixedBytes;
  const auto row = [&]<class T>(const RowColumn<T>& c) { bytes += kCountBytes + sizeof(T) * length(c, record); };
  for_each_run_column([](const auto&) {}, row);
  for (std::size_t o = 0; o < outputs; ++o) bytes += kCountBytes + sizeof(double) * output_length(o);
  return bytes;
}

[[noreturn]] void system_failure(const std::string& path, const std::string& what, int error = errno) {
  throw std::system_error(error, std::generic_category(), path + ": " + what);
}

// "" if a progress record is possible: a finite, non-negative wall time, counts ≥ 0.
std::string progress_problem(const JournalProgress& p) {
  if (!std::isfinite(p.wall_seconds) || p.wall_seconds < 0)
    return "wall_seconds = " + std::to_string(p.wall_seconds) + ", allowed a finite number ≥ 0";
  if (p.env_steps < 0 || p.threads < 0 || p.lanes < 0)
    return "env_steps " + std::to_string(p.env_steps) + ", threads " + std::to_string(p.threads) + ", lanes " +
           std::to_string(p.lanes) + ": allowed ≥ 0";
  return "";
}

// ---- encoding ----
struct Encoder {
  std::vector<unsigned char> bytes;
  template <class T>
  void put(T v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof v);
  }
  void put_string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  template <class T>
  void put_array(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(T));
  }
};

// ---- decoding: every read is bounds-checked; a short payload throws FormatError ----
struct Decoder {
  const unsigned char* at;
  const unsigned char* end;
  const std::string& where;
  void need(std::uint64_t n) const {
    if (n > static_cast<std::uint64_t>(end - at)) throw FormatError(where + ": record shorter than its contents");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::string get_string() {
    const std::uint32_t n = get<std::uint32_t>();
    if (n > static_cast<std::uint64_t>(limits::kMaxTextBytes))
      throw FormatError(where + ": a text of " + std::to_string(n) + " bytes, allowed at most " +
                        std::to_string(limits::kMaxTextBytes));
    need(n);
    std::string s(reinterpret_cast<const char*>(at), n);
    at += n;
    return s;
  }
  template <class T>
  void get_array(std::vector<T>& v, std::uint64_t max_count) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > max_count) throw FormatError(where + ": an array of " + std::to_string(n) + " values, at most " +
                                         std::to_string(max_count) + " fit the study");
    need(n * sizeof(T));
    v.resize(static_cast<std::size_t>(n));
    if (n > 0) std::memcpy(v.data(), at, static_cast<std::size_t>(n) * sizeof(T));  // data() may be null
    at += n * sizeof(T);
  }
};

std::vector<unsigned char> encode_header(const JournalHeader& h) {
  Encoder e;
  e.put_string(h.hmco_version);
  e.put_string(h.git_commit);
  e.put_string(h.command_line);
  e.put_string(h.shard);
  e.put_string(h.config_toml);
  for (std::int64_t v : {h.shape.runs, h.shape.replicates, h.shape.updates, h.shape.params, h.shape.agents,
                         h.shape.episodes, h.first_run, h.end_run})
    e.put(v);
  e.put(static_cast<std::uint32_t>(h.shape.outputs.size()));
  for (const OutputColumn& c : h.shape.outputs) {
    e.put_string(c.name);
    e.put(static_cast<std::uint8_t>(c.per_update ? 1 : 0));
  }
  return e.bytes;
}

std::vector<unsigned char> encode_run(const RunRecord& r) {
  Encoder e;
  e.bytes.reserve(payload_bytes(r, r.outputs.size(),
                                [](const auto& column, RunRecord& record) { return column.field(record).size(); },
                                [&](std::size_t o) { return r.outputs[o].size(); }));
  e.put(std::int64_t{r.spec.run});
  e.put(static_cast<std::int32_t>(r.status));
  e.put(std::int32_t{r.n_updates});
  e.put(std::int64_t{r.n_episodes});
  e.put(std::int64_t{r.n_steps});
  e.put(std::int32_t{r.n_skipped});
  e.put(std::int32_t{r.rows});
  e.put_array(r.theta);
  e.put_array(r.grad);
  e.put_array(r.return_mean);
  e.put_array(r.loop_episodes);
  e.put_array(r.sigma);
  e.put_array(r.theta_final);
  e.put_array(r.episode_returns);
  for (const std::vector<double>& values : r.outputs) e.put_array(values);
  return e.bytes;
}


RunRecord decode_run(Decoder& d, const JournalHeader& h, const std::string& where) {
  RunRecord r;
  r.spec.run = d.get<std::int64_t>();
  const std::int32_t status = d.get<std::int32_t>();
  r.n_updates = d.get<std::int32_t>();
  r.n_episodes = d.get<std::int64_t>();
  r.n_steps = d.get<std::int64_t>();
  r.n_skipped = d.get<std::int32_t>();
  r.rows = d.get<std::int32_t>();
  const RecordShape& s = h.shape;
  if (r.spec.run < 0 || r.spec.run >= s.runs) throw FormatError(where + ": run index " + std::to_string(r.spec.run) + " outside the study");
  if (status < 0 || status > 3) throw FormatError(where + ": status " + std::to_string(status) + " is not a finished status");
  if (r.rows < 0 || r.rows > s.updates) throw FormatError(where + ": " + std::to_string(r.rows) + " trace rows, at most " + std::to_string(s.updates));
  r.status = static_cast<Status>(status);
  r.spec.cell = static_cast<std::int32_t>(r.spec.run / s.replicates);
  r.spec.replicate = static_cast<std::int32_t>(r.spec.run % s.replicates);
  const std::uint64_t rows = static_cast<std::uint64_t>(r.rows), p = static_cast<std::uint64_t>(s.params),
                      a = static_cast<std::uint64_t>(s.agents);
  d.get_array(r.theta, rows * p);
  d.get_array(r.grad, rows * p);
  d.get_array(r.return_mean, rows);
  d.get_array(r.loop_episodes, rows);
  d.get_array(r.sigma, rows * a);
  d.get_array(r.theta_final, p);
  d.get_array(r.episode_returns, static_cast<std::uint64_t>(s.episodes));
  r.outputs.resize(s.outputs.size());
  for (std::size_t o = 0; o < s.outputs.size(); ++o) d.get_array(r.outputs[o], output_length(s.outputs[o], rows));
  if (d.at != d.end) throw FormatError(where + ": record longer than its contents");
  const std::string problem = record_problem(r, s);
  if (!problem.empty()) throw FormatError(where + ": " + problem);
  return r;
}

// pread exactly n bytes at `offset`; false if the file ends first.
bool read_exact(int fd, void* out, std::size_t n, std::int64_t offset, const std::string& path) {
  auto* p = static_cast<unsigned char*>(out);
  while (n > 0) {
    const ssize_t got = ::pread(fd, p, n, offset);
    if (got < 0) {
      if (errno == EINTR) continue;
      system_failure(path, "read");
    }
    if (got == 0) return false;
    p += got;
    n -= static_cast<std::size_t>(got);
    offset += got;
  }
  return true;
}

// The journal opened as a regular file (a FIFO is refused, never waited on); FormatError if it is
// missing or not a regular file, std::system_error for another failure.
struct ReadFd {
  InputFile file;
  int fd;
  explicit ReadFd(const std::string& path) : file(path), fd(file.fd()) {
    if (file.ok()) return;
    if (file.missing() || file.error() == 0) throw FormatError(path + ": " + file.problem());
    system_failure(path, "open", file.error());
  }
};

struct Frame {
  std::uint32_t kind = 0;
  std::uint64_t length = 0;
  std::uint32_t crc = 0;
};

// Reads and checks the frame and payload at `offset`; "" on success, else why not.
std::string read_record(int fd, std::int64_t offset, std::int64_t file_bytes, std::uint64_t max_payload, Frame& frame,
                        std::vector<unsigned char>& payload, const std::string& path) {
  unsigned char raw[kFrameBytes];
  if (offset + static_cast<std::int64_t>(kFrameBytes) > file_bytes || !read_exact(fd, raw, kFrameBytes, offset, path))
    return "the file ends inside a record frame (a write cut short)";
  if (std::memcmp(raw, kRecordMagic, 4) != 0) return "no record marker";
  std::memcpy(&frame.kind, raw + 4, 4);
  std::memcpy(&frame.length, raw + 8, 8);
  std::memcpy(&frame.crc, raw + 16, 4);
  if (frame.kind != kKindRun && frame.kind != kKindProgress) return "unknown record kind " + std::to_string(frame.kind);
  if (frame.length > max_payload) return "record length " + std::to_string(frame.length) + " exceeds what the study can produce";
  if (offset + static_cast<std::int64_t>(kFrameBytes + frame.length) > file_bytes)
    return "the file ends inside a record (a write cut short)";
  payload.resize(static_cast<std::size_t>(frame.length));
  if (!read_exact(fd, payload.data(), payload.size(), offset + static_cast<std::int64_t>(kFrameBytes), path))
    return "the file ends inside a record (a write cut short)";
  if (crc32_update(0, payload.data(), payload.size()) != frame.crc) return "record checksum mismatch";
  return {};
}

JournalHeader read_header(int fd, std::int64_t file_bytes, std::int64_t* header_end, const std::string& path) {
  unsigned char raw[20];
  if (file_bytes < 20 || !read_exact(fd, raw, sizeof raw, 0, path) || std::memcmp(raw, kJournalMagic, 8) != 0)
    throw FormatError(path + ": not an hmco run journal (no HMCOJRNL header)");
  std::uint32_t version = 0, length = 0, crc = 0;
  std::memcpy(&version, raw + 8, 4);
  std::memcpy(&length, raw + 12, 4);
  std::memcpy(&crc, raw + 16, 4);
  if (version != kJournalFormatVersion)
    throw FormatError(path + ": run journal format " + std::to_string(version) + ", this hmco reads format " +
                      std::to_string(kJournalFormatVersion) +
                      (version < kJournalFormatVersion
                           ? " (an older hmco wrote it: finish the run with that hmco, or start it again)"
                           : " (a newer hmco wrote it: finish the run with that hmco)"));
  if (length > kMaxHeaderPayload || 20 + static_cast<std::int64_t>(length) > file_bytes)
    throw FormatError(path + ": run journal header damaged (length)");
  std::vector<unsigned char> payload(length);
  if (!read_exact(fd, payload.data(), length, 20, path) || crc32_update(0, payload.data(), length) != crc)
    throw FormatError(path + ": run journal header damaged (checksum mismatch)");
  const std::string where = path + ": journal header";
  Decoder d{payload.data(), payload.data() + payload.size(), where};
  JournalHeader h;
  h.hmco_version = d.get_string();
  h.git_commit = d.get_string();
  h.command_line = d.get_string();
  h.shard = d.get_string();
  h.config_toml = d.get_string();
  for (std::int64_t* v : {&h.shape.runs, &h.shape.replicates, &h.shape.updates, &h.shape.params, &h.shape.agents,
                          &h.shape.episodes, &h.first_run, &h.end_run})
    *v = d.get<std::int64_t>();
  const std::uint32_t outputs = d.get<std::uint32_t>();
  if (outputs > kMaxOutputs)
    throw FormatError(where + ": " + std::to_string(outputs) + " scenario outputs, allowed at most " +
                      std::to_string(kMaxOutputs));
  for (std::uint32_t o = 0; o < outputs; ++o) {
    OutputColumn c;
    c.name = d.get_string();
    c.per_update = d.get<std::uint8_t>() != 0;
    h.shape.outputs.push_back(std::move(c));
  }
  if (d.at != d.end) throw FormatError(path + ": run journal header longer than its contents");
  if (const std::string problem = header_problem(h); !problem.empty())
    throw FormatError(path + ": run journal header holds an impossible study: " + problem);
  *header_end = 20 + static_cast<std::int64_t>(length);
  return h;
}

}  // namespace

std::string header_problem(const JournalHeader& h) {
  if (std::string problem = shape_problem(h.shape); !problem.empty()) return problem;
  if (h.first_run < 0 || h.first_run > h.end_run || h.end_run > h.shape.runs)
    return "runs [" + std::to_string(h.first_run) + ", " + std::to_string(h.end_run) + ") outside the study's [0, " +
           std::to_string(h.shape.runs) + ")";
  const std::pair<const char*, const std::string*> texts[] = {{"hmco_version", &h.hmco_version},
                                                              {"git_commit", &h.git_commit},
                                                              {"command_line", &h.command_line},
                                                              {"shard", &h.shard},
                                                              {"config_toml", &h.config_toml}};
  for (const auto& [name, text] : texts)
    if (text->size() > static_cast<std::size_t>(limits::kMaxTextBytes))
      return std::string(name) + " is " + std::to_string(text->size()) + " bytes, allowed at most " +
             std::to_string(limits::kMaxTextBytes);
  if (h.shape.outputs.size() > kMaxOutputs)
    return std::to_string(h.shape.outputs.size()) + " scenario outputs, allowed at most " + std::to_string(kMaxOutputs);
  for (const OutputColumn& c : h.shape.outputs)
    if (c.name.empty() || c.name.size() > static_cast<std::size_t>(limits::kMaxNameLength))
      return "a scenario output name of " + std::to_string(c.name.size()) + " bytes, allowed 1 to " +
             std::to_string(limits::kMaxNameLength);
  return "";
}

std::vector<RunOffset> records_by_run(const JournalScan& scan) {
  std::vector<RunOffset> out = scan.records;
  std::sort(out.begin(), out.end(), [](const RunOffset& a, const RunOffset& b) { return a.run < b.run; });
  return out;
}

std::vector<unsigned char> encode_run_record(const RunRecord& record) { return encode_run(record); }

RunRecord decode_run_record(const unsigned char* bytes, std::size_t size, const RecordShape& shape,
                            const std::string& where) {
  if (size > max_run_payload(shape))
    throw FormatError(where + ": record length " + std::to_string(size) + " exceeds what the study can produce");
  JournalHeader header;
  header.shape = shape;
  Decoder d{bytes, bytes + size, where};
  return decode_run(d, header, where);
}

bool is_journal(const std::string& path) {
  const InputFile f(path);
  char magic[8] = {};
  return f.ok() && ::pread(f.fd(), magic, 8, 0) == 8 && std::memcmp(magic, kJournalMagic, 8) == 0;
}

JournalScan scan_journal(const std::string& path) {
  const ReadFd f(path);
  JournalScan scan;
  scan.file_bytes = f.file.size();
  std::int64_t at = 0;
  scan.header = read_header(f.fd, scan.file_bytes, &at, path);
  std::unordered_set<std::int64_t> seen;  // grows with the records found (each takes > 100 bytes of file)
  const std::uint64_t max_payload = std::max<std::uint64_t>(max_run_payload(scan.header.shape), kProgressBytes);
  Frame frame;
  std::vector<unsigned char> payload;
  while (at < scan.file_bytes) {
    const std::string where = path + ": record at byte " + std::to_string(at);
    std::string problem = read_record(f.fd, at, scan.file_bytes, max_payload, frame, payload, path);
    if (problem.empty()) {
      try {
        Decoder d{payload.data(), payload.data() + payload.size(), where};
        if (frame.kind == kKindProgress) {
          if (frame.length != kProgressBytes) throw FormatError(where + ": progress record of the wrong size");
          JournalProgress p;
          p.wall_seconds = d.get<double>();
          p.env_steps = d.get<std::int64_t>();
          p.threads = d.get<std::int32_t>();
          p.lanes = d.get<std::int32_t>();
          if (const std::string problem = progress_problem(p); !problem.empty())
            throw FormatError(where + ": impossible progress values: " + problem);
          const double wall = scan.progress.wall_seconds + p.wall_seconds;
          std::int64_t steps = 0;
          if (!std::isfinite(wall) || __builtin_add_overflow(scan.progress.env_steps, p.env_steps, &steps))
            throw FormatError(where + ": impossible progress values: the sums overflow");
          scan.progress.wall_seconds = wall;
          scan.progress.env_steps = steps;
          scan.progress.threads = p.threads;
          scan.progress.lanes = p.lanes;
        } else {
          const RunRecord r = decode_run(d, scan.header, where);
          if (r.spec.run < scan.header.first_run || r.spec.run >= scan.header.end_run)
            throw FormatError(where + ": run " + std::to_string(r.spec.run) + " is outside this output's runs");
          std::int64_t steps = 0;
          if (__builtin_add_overflow(scan.env_steps, r.n_steps, &steps))
            throw FormatError(where + ": run " + std::to_string(r.spec.run) + ": n_steps overflow the sum");
          if (!seen.insert(r.spec.run).second)
            throw FormatError(where + ": run " + std::to_string(r.spec.run) + " appears twice");
          scan.records.push_back({r.spec.run, at});
          ++scan.runs_done;
          scan.env_steps = steps;
        }
      } catch (const FormatError& e) {
        problem = e.what();
      }
    }
    if (!problem.empty()) {
      scan.tail_problem = "byte " + std::to_string(at) + " of " + std::to_string(scan.file_bytes) + ": " + problem;
      break;
    }
    at += static_cast<std::int64_t>(kFrameBytes + frame.length);
    scan.valid_bytes = at;
  }
  if (scan.valid_bytes == 0) {
    std::int64_t header_end = 0;
    read_header(f.fd, scan.file_bytes, &header_end, path);
    scan.valid_bytes = std::min(header_end, scan.file_bytes);
  }
  return scan;
}

JournalReader::JournalReader(const std::string& path, const JournalScan& scan) : path_(path), header_(scan.header) {
  ReadFd f(path);
  file_bytes_ = f.file.size();
  fd_ = f.file.release();
}

JournalReader::~JournalReader() { ::close(fd_); }

RunRecord JournalReader::read(std::int64_t offset) {
  Frame frame;
  const std::string where = path_ + ": record at byte " + std::to_string(offset);
  const std::string problem =
      read_record(fd_, offset, file_bytes_, max_run_payload(header_.shape), frame, payload_, path_);
  if (!problem.empty()) throw FormatError(where + ": " + problem);
  if (frame.kind != kKindRun) throw FormatError(where + ": not a run record");
  Decoder d{payload_.data(), payload_.data() + payload_.size(), where};
  return decode_run(d, header_, where);
}

RunRecord read_journal_record(const std::string& path, const JournalScan& scan, std::int64_t offset) {
  return JournalReader(path, scan).read(offset);
}

// ---- writing ----

JournalWriter::JournalWriter(std::string path, int fd, std::int64_t bytes, RecordShape shape)
    : path_(std::move(path)), fd_(fd), id_(results::file_id_of(fd)), bytes_(bytes), shape_(shape) {}

JournalWriter::JournalWriter(JournalWriter&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), id_(o.id_), bytes_(o.bytes_), shape_(o.shape_),
      failure_(std::move(o.failure_)) {
  o.fd_ = -1;
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

JournalWriter JournalWriter::create(const std::string& path, const JournalHeader& header) {
  if (const std::string problem = header_problem(header); !problem.empty())
    throw std::invalid_argument("run journal " + path + ": not created, its header would hold an impossible study: " +
                                problem);
  try {
    inject_fault("journal_create");
  } catch (const std::system_error& e) {
    system_failure(path, std::string("cannot create the run journal (") + e.what() + ")", e.code().value());
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) system_failure(path, "cannot create the run journal");
  JournalWriter w(path, fd, 0, header.shape);
  const std::vector<unsigned char> payload = encode_header(header);
  Encoder e;
  e.bytes.assign(kJournalMagic, kJournalMagic + 8);
  e.put(kJournalFormatVersion);
  e.put(static_cast<std::uint32_t>(payload.size()));
  e.put(crc32_update(0, payload.data(), payload.size()));
  e.bytes.insert(e.bytes.end(), payload.begin(), payload.end());
  for (std::size_t done = 0; done < e.bytes.size();) {
    const ssize_t n = ::write(fd, e.bytes.data() + done, e.bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      remove_if_same(path, w.file_id());
      system_failure(path, "cannot write the run journal's header", error);
    }
    done += static_cast<std::size_t>(n);
  }
  w.bytes_ = static_cast<std::int64_t>(e.bytes.size());
  try {
    w.sync();
  } catch (...) {
    remove_if_same(path, w.file_id());  // a journal that is not durable from its first byte is not started
    throw;
  }
  return w;
}

JournalWriter JournalWriter::reopen(const std::string& path, const JournalScan& scan) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) system_failure(path, "cannot open the run journal");
  JournalWriter w(path, fd, scan.valid_bytes, scan.header.shape);
  if (::ftruncate(fd, scan.valid_bytes) != 0) system_failure(path, "cannot cut the damaged tail of the run journal");
  return w;
}

void JournalWriter::append_frame(std::uint32_t kind, const std::vector<unsigned char>& payload) {
  if (!failure_.empty()) throw std::runtime_error(path_ + ": not appended, an earlier write failed: " + failure_);
  unsigned char frame[kFrameBytes] = {};
  std::memcpy(frame, kRecordMagic, 4);
  std::memcpy(frame + 4, &kind, 4);
  const std::uint64_t length = payload.size();
  std::memcpy(frame + 8, &length, 8);
  const std::uint32_t crc = crc32_update(0, payload.data(), payload.size());
  std::memcpy(frame + 16, &crc, 4);
  const auto fail = [&](int error, const std::string& what) {
    // Cut back to the last whole record so the journal on disk stays valid.
    const int cut = ::ftruncate(fd_, bytes_);
    failure_ = what + ": " + std::strerror(error) + (cut == 0 ? "" : " (and the damaged tail could not be cut off)");
    throw std::system_error(error, std::generic_category(), path_ + ": " + what);
  };
  try {
    inject_fault("journal_append");
  } catch (const std::system_error& e) {
    fail(e.code().value(), "appending a run record failed (injected)");
  }
  // One writev keeps frame and payload together.
  const unsigned char* pieces[2] = {frame, payload.data()};
  const std::size_t sizes[2] = {kFrameBytes, payload.size()};
  std::int64_t at = bytes_;
  for (int i = 0; i < 2; ++i) {
    for (std::size_t done = 0; done < sizes[i];) {
      const ssize_t n = ::pwrite(fd_, pieces[i] + done, sizes[i] - done, at);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail(errno, "appending a run record failed");
      done += static_cast<std::size_t>(n);
      at += n;
    }
  }
  bytes_ = at;
}

std::int64_t JournalWriter::append(const RunRecord& record) {
  const std::string problem = record_problem(record, shape_);
  if (!problem.empty()) throw std::invalid_argument("run journal " + path_ + ": " + problem);
  const std::int64_t offset = bytes_;
  append_frame(kKindRun, encode_run(record));
  return offset;
}

void JournalWriter::append_progress(const JournalProgress& p) {
  if (const std::string problem = progress_problem(p); !problem.empty())
    throw std::invalid_argument("run journal " + path_ + ": progress not appended: " + problem);
  Encoder e;
  e.put(p.wall_seconds);
  e.put(p.env_steps);
  e.put(p.threads);
  e.put(p.lanes);
  append_frame(kKindProgress, e.bytes);
}

void JournalWriter::sync() {
  if (fd_ < 0) return;
  try {
    inject_fault("journal_sync");
  } catch (const std::system_error& e) {
    failure_ = e.what();
    system_failure(path_, std::string("cannot make the run journal durable (") + e.what() + ")", e.code().value());
  }
  if (::fdatasync(fd_) != 0) {
    failure_ = std::string("fdatasync: ") + std::strerror(errno);
    system_failure(path_, "cannot make the run journal durable (fdatasync)");
  }
}

void JournalWriter::close() {
  if (fd_ < 0) return;
  sync();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) system_failure(path_, "close");
}

std::uint64_t max_run_payload(const RecordShape& s) {
  // Every row at its file length (all trace rows, E episodes), every scenario output too.
  const RunRecord none;
  return payload_bytes(
      none, s.outputs.size(),
      [&](const auto& column, RunRecord&) -> std::uint64_t {
        return record_length(run_variable(column.id), static_cast<std::size_t>(s.updates), s);
      },
      [&](std::size_t o) -> std::uint64_t { return output_length(s.outputs[o], static_cast<std::size_t>(s.updates)); });
}

}  // namespace hmco::results
