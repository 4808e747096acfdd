#include "studies/mpi/mpi_run.hpp"

#include <mpi.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/run_journal.hpp"
#include "engine/runner.hpp"
#include "studies/cli/command_error.hpp"
#include "studies/cli/journal_appender.hpp"
#include "studies/cli/progress.hpp"
#include "studies/cli/record_queue.hpp"
#include "studies/cli/resource_bounds.hpp"
#include "studies/cli/run_steps.hpp"
#include "studies/cli/stop_signals.hpp"
#include "studies/config/study_loader.hpp"

namespace hmco::cli {
namespace {

// ---- messages (MPI_COMM_WORLD, bytes) ----
enum Tag : int {
  kTagRequest = 1,  // worker → 0: i64 the batch size it wants at least (its lanes)
  kTagBatch,        // 0 → worker: i64 run indices, ascending; none = no runs left
  kTagRecord,       // worker → 0: one finished run, the journal's run payload (encode_run_record)
  kTagDone,         // worker → 0: its engine has stopped: WorkerSummary
  kTagError,        // worker → 0: its engine failed: the message
  kTagStop,         // 0 → worker: stop now (signal, error, journal write failure)
  kTagFinal,        // 0 → worker: i32 the exit code of the study
};

struct WorkerSummary {
  std::int64_t runs_done = 0, env_steps = 0;
  double wall_seconds = 0;
  std::int32_t threads = 0, lanes = 0;
  std::int32_t interrupted = 0;  // it stopped on its own signal
};

template <class T>
std::vector<unsigned char> bytes_of(const T& value) {
  std::vector<unsigned char> b(sizeof value);
  std::memcpy(b.data(), &value, sizeof value);
  return b;
}
std::vector<unsigned char> bytes_vector(const std::vector<std::int64_t>& v) {
  std::vector<unsigned char> b(v.size() * sizeof(std::int64_t));
  if (!v.empty()) std::memcpy(b.data(), v.data(), b.size());
  return b;
}
template <class T>
T value_of(const std::vector<unsigned char>& b) {
  T v{};
  if (b.size() != sizeof v) throw std::runtime_error("MPI message of " + std::to_string(b.size()) + " bytes, expected " +
                                                     std::to_string(sizeof v));
  std::memcpy(&v, b.data(), sizeof v);
  return v;
}

// Open MPI's blocking calls spin a core while they wait; on a node whose cores the engine uses
// (or oversubscribed) that spinning takes them from the engine, so waits poll and sleep.
void nap() { std::this_thread::sleep_for(std::chrono::microseconds(500)); }

void wait_polling(MPI_Request* request) {
  int done = 0;
  for (;;) {
    MPI_Test(request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    nap();
  }
}

// Messages on their way out. Never a blocking send: a message above the eager limit (a few KiB: a
// run record, a large batch) completes only once the receiver posts its receive, so two ranks each
// blocked sending to the other would wait for ever; every loop keeps receiving while this drains.
// MPI keeps messages between two ranks in the order they were posted.
class Outbox {
 public:
  void post(std::vector<unsigned char> bytes, int to, int tag) {
    if (bytes.size() > static_cast<std::size_t>(INT_MAX))
      throw std::runtime_error("a message of " + std::to_string(bytes.size()) + " bytes is larger than MPI sends in one");
    auto p = std::make_unique<Pending>();
    p->bytes = std::move(bytes);
    MPI_Isend(p->bytes.data(), static_cast<int>(p->bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD, &p->request);
    pending_.push_back(std::move(p));
  }
  // Forgets the messages that have gone; true if any did.
  bool progress() {
    const std::size_t before = pending_.size();
    std::erase_if(pending_, [](const std::unique_ptr<Pending>& p) {
      int done = 0;
      MPI_Test(&p->request, &done, MPI_STATUS_IGNORE);
      return done != 0;
    });
    return pending_.size() != before;
  }
  std::size_t size() const { return pending_.size(); }
  // Waits until every message has gone (the receivers are receiving), at most `seconds`.
  bool flush(double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (progress(), !pending_.empty() && std::chrono::steady_clock::now() < until) nap();
    return pending_.empty();
  }

 private:
  struct Pending {
    std::vector<unsigned char> bytes;  // stays put until the send completes
    MPI_Request request;
  };
  std::vector<std::unique_ptr<Pending>> pending_;
};

struct Message {
  int source = -1, tag = 0;
  std::vector<unsigned char> bytes;
};

// One waiting message from `source` (any if MPI_ANY_SOURCE), received; false if none waits.
bool try_receive(Message* m, int source = MPI_ANY_SOURCE) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  m->source = status.MPI_SOURCE;
  m->tag = status.MPI_TAG;
  m->bytes.resize(static_cast<std::size_t>(count));
  MPI_Recv(m->bytes.data(), count, MPI_BYTE, m->source, m->tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return true;
}

// ---- one rank's engine: batch after batch on its own thread ----

// Batches for this rank's engine thread; end() when no more will come.
class BatchInbox {
 public:
  void put(std::vector<std::int64_t> batch) {
    std::lock_guard<std::mutex> lock(mutex_);
    batches_.push_back(std::move(batch));
    changed_.notify_all();
  }
  void end() {
    std::lock_guard<std::mutex> lock(mutex_);
    ended_ = true;
    changed_.notify_all();
  }
  std::size_t waiting() {
    std::lock_guard<std::mutex> lock(mutex_);
    return batches_.size();
  }
  bool ended() {
    std::lock_guard<std::mutex> lock(mutex_);
    return ended_;
  }
  // The next batch; false once ended and empty, or when `stop` is raised.
  bool take(std::vector<std::int64_t>* batch, const std::atomic<bool>& stop) {
    std::unique_lock<std::mutex> lock(mutex_);
    while (batches_.empty() && !ended_ && !stop.load()) changed_.wait_for(lock, std::chrono::milliseconds(20));
    if (batches_.empty() || stop.load()) return false;
    *batch = std::move(batches_.front());
    batches_.pop_front();
    return true;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<std::int64_t>> batches_;
  bool ended_ = false;
};

class RankEngine {
 public:
  // Runs every batch of `inbox` through run_study, handing each finished run to `sink`; `done` is
  // called on the engine thread when it stops (inbox ended, stop, or an engine error).
  RankEngine(const Study& study, EngineOptions options, BatchInbox& inbox, RecordSink sink, std::atomic<bool>& stop,
             std::function<void()> done)
      : thread_([this, &study, options, &inbox, sink = std::move(sink), &stop, done = std::move(done)] {
          const auto t0 = std::chrono::steady_clock::now();
          try {
            std::vector<std::int64_t> batch;
            while (inbox.take(&batch, stop)) {
              EngineSummary s;
              run_study(study, batch, options, sink, &stop, &s);
              summary_.threads_used = std::max(summary_.threads_used, s.threads_used);
              summary_.lanes_used = std::max(summary_.lanes_used, s.lanes_used);
              summary_.runs_done += s.runs_done;
              summary_.env_steps += s.env_steps;
            }
          } catch (...) {
            error_ = std::current_exception();
            stop.store(true);
          }
          summary_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          done();
        }) {}
  ~RankEngine() { join(); }
  void join() {
    if (thread_.joinable()) thread_.join();
  }
  const EngineSummary& summary() const { return summary_; }
  std::exception_ptr error() const { return error_; }

 private:
  EngineSummary summary_;
  std::exception_ptr error_;
  std::thread thread_;  // last: started once the rest is constructed
};

// The smallest batch that keeps this rank's lanes full (run_study's own defaults).
std::int64_t lanes_of(const RunArgs& args, const Study& study) {
  const int threads = args.threads > 0 ? args.threads : tbb::this_task_arena::max_concurrency();
  return args.lanes > 0 ? args.lanes : static_cast<std::int64_t>(default_lanes_per_thread(study)) * threads;
}

// Guided self-scheduling: half of an even share of what is left, but at least a rank's lanes (or
// its even share, when fewer runs are left than that), so batches shrink towards the end and the
// ranks finish together however the run lengths fall.
class Dealer {
 public:
  Dealer(const std::vector<std::int64_t>& runs, int ranks) : runs_(runs), ranks_(ranks) {}
  bool empty() const { return next_ == runs_.size(); }
  std::vector<std::int64_t> deal(std::int64_t lanes) {
    const std::int64_t left = static_cast<std::int64_t>(runs_.size() - next_);
    const std::int64_t share = (left + ranks_ - 1) / ranks_;
    const std::int64_t n = std::min(left, std::max((left + 2 * ranks_ - 1) / (2 * ranks_), std::min(lanes, share)));
    std::vector<std::int64_t> batch(runs_.begin() + static_cast<std::ptrdiff_t>(next_),
                                    runs_.begin() + static_cast<std::ptrdiff_t>(next_ + static_cast<std::size_t>(n)));
    next_ += static_cast<std::size_t>(n);
    return batch;
  }

 private:
  const std::vector<std::int64_t>& runs_;
  int ranks_;
  std::size_t next_ = 0;
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// How long rank 0 waits, once the journal is closed after a stop, for the workers to say they have
// stopped (an orderly MPI_Finalize); a rank that died never does.
constexpr double kStopGraceSeconds = 5.0;

// Rank 0 also computes unless HMCO_MPI_COORDINATOR_COMPUTES=0 (measured in DESIGN.md "Scaling out").
bool coordinator_computes() {
  const char* v = std::getenv("HMCO_MPI_COORDINATOR_COMPUTES");
  return v == nullptr || std::strcmp(v, "0") != 0;
}

// ---- rank 0 ----

int coordinate(const RunArgs& args, RunSetup& setup, int ranks) {
  std::atomic<bool>& stop = stop_flag();
  const int workers = ranks - 1;
  Outcome out;
  RecordQueue queue(kRecordQueueCapacity);
  Progress progress(setup.shard.runs(), args.quiet);
  // A precision study (precision_rounds.hpp): setup.runs is its first round; the next is dealt once
  // every run of this one is back (its records decide the cells), and requests wait until then.
  PrecisionRounds* const rounds = setup.precision.get();
  const std::int64_t already = rounds ? setup.journal.scan.runs_done
                                      : setup.shard.runs() - static_cast<std::int64_t>(setup.runs.size());
  const auto t0 = std::chrono::steady_clock::now();
  std::thread writer([&] {
    out.appended = append_finished_runs(queue, *setup.journal.writer, &setup.journal.scan,
                                        {args.checkpoint_seconds, args.checkpoint_runs}, progress, stop, already);
  });

  const int dealt_ranks = coordinator_computes() ? ranks : workers;
  std::vector<std::int64_t> round = setup.runs;
  auto dealer = std::make_unique<Dealer>(round, dealt_ranks);
  std::atomic<std::int64_t> round_left{static_cast<std::int64_t>(round.size())};  // dealt or not, not back yet
  bool rounds_over = rounds == nullptr;  // no run will be dealt after the dealer's
  const auto returned = [&](const RunRecord& rec) {
    if (!rounds) return;
    rounds->add(rec);
    --round_left;
  };
  BatchInbox inbox;
  std::atomic<bool> local_done{false};
  std::unique_ptr<RankEngine> engine;
  if (coordinator_computes())
    engine = std::make_unique<RankEngine>(setup.study, EngineOptions{args.threads, args.lanes}, inbox,
                                          [&](RunRecord&& rec) {
                                            returned(rec);
                                            queue.push(std::move(rec));
                                          },
                                          stop, [&] { local_done.store(true); });
  else
    local_done.store(true);
  const std::int64_t local_lanes = lanes_of(args, setup.study);
  const results::RecordShape shape = results::record_shape(setup.study);

  std::vector<bool> done(static_cast<std::size_t>(ranks), false);
  int workers_done = 0;
  std::vector<WorkerSummary> summaries(static_cast<std::size_t>(ranks));
  std::int64_t remote_steps = 0;
  std::string remote_error;
  Outbox outbox;
  Message m;
  std::vector<std::pair<int, std::int64_t>> waiting;  // requests (rank, lanes) held until the next round
  // Until every rank's engine has stopped, or at once when the study stops early.
  while (!stop.load() && !(workers_done == workers && local_done.load())) {
    bool busy = false;
    if (!rounds_over && dealer->empty() && round_left.load() == 0) {  // every run of the round is back
      round = rounds->next_runs();
      dealer = std::make_unique<Dealer>(round, dealt_ranks);
      round_left.store(static_cast<std::int64_t>(round.size()));
      rounds_over = round.empty();
    }
    const bool no_more = dealer->empty() && rounds_over;
    for (auto it = waiting.begin(); it != waiting.end() && (no_more || !dealer->empty());) {
      outbox.post(bytes_vector(no_more ? std::vector<std::int64_t>{} : dealer->deal(it->second)), it->first, kTagBatch);
      it = waiting.erase(it);
    }
    if (engine && !inbox.ended()) {
      if (no_more) inbox.end();
      else if (!dealer->empty() && inbox.waiting() == 0) inbox.put(dealer->deal(local_lanes));
    }
    while (!stop.load() && try_receive(&m)) {
      busy = true;
      const std::size_t r = static_cast<std::size_t>(m.source);
      if (m.tag == kTagRequest) {
        if (dealer->empty() && !rounds_over) waiting.emplace_back(m.source, value_of<std::int64_t>(m.bytes));
        else
          outbox.post(bytes_vector(dealer->empty() ? std::vector<std::int64_t>{}
                                                   : dealer->deal(value_of<std::int64_t>(m.bytes))),
                      m.source, kTagBatch);
      } else if (m.tag == kTagRecord) {
        try {
          RunRecord rec = results::decode_run_record(m.bytes.data(), m.bytes.size(), shape,
                                                     "the run record from rank " + std::to_string(m.source));
          remote_steps += rec.n_steps;
          returned(rec);
          queue.push(std::move(rec));
        } catch (const std::exception& e) {
          remote_error = e.what();
          stop.store(true);
        }
      } else if (m.tag == kTagDone) {
        summaries[r] = value_of<WorkerSummary>(m.bytes);
        if (!done[r]) ++workers_done;
        done[r] = true;
        if (summaries[r].interrupted) stop.store(true);  // it had its own signal: the study stops
      } else if (m.tag == kTagError) {
        remote_error = "rank " + std::to_string(m.source) + ": " + std::string(m.bytes.begin(), m.bytes.end());
        stop.store(true);
      }
    }
    if (outbox.progress()) busy = true;
    if (!busy) nap();
  }
  if (stop.load()) {
    for (int r = 1; r < ranks; ++r)
      if (!done[static_cast<std::size_t>(r)]) outbox.post({}, r, kTagStop);
  }
  inbox.end();
  if (engine) engine->join();
  queue.producers_done();
  writer.join();
  progress.finish(out.appended.done, out.appended.steps);

  // The numbers of the whole job: every rank's threads and lanes, all steps simulated.
  EngineSummary& total = out.summary;
  if (engine) {
    total = engine->summary();
    if (engine->error()) out.engine_error = engine->error();
  }
  total.wall_seconds = seconds_since(t0);
  total.env_steps += remote_steps;
  for (int r = 1; r < ranks; ++r) {
    total.threads_used += summaries[static_cast<std::size_t>(r)].threads;
    total.lanes_used += summaries[static_cast<std::size_t>(r)].lanes;
  }
  if (!out.engine_error && !remote_error.empty())
    out.engine_error = std::make_exception_ptr(std::runtime_error(remote_error));
  if (out.engine_error || !out.appended.failure.empty()) stop.store(true);
  char resources[96];
  std::snprintf(resources, sizeof resources, "%d ranks, %d threads, %d lanes", ranks, total.threads_used,
                total.lanes_used);
  const int code = finish_run(args, setup, out, resources);
  if (code == kExitInterrupted)
    std::fprintf(stderr, "hmco run: under MPI, launch it the same way (mpirun or srun, any number of ranks); mpirun also "
                 "stops every rank when one dies, and its message then names that rank\n");

  // The journal is closed or the file published: let the workers go (the ones still alive).
  const auto stopped_at = std::chrono::steady_clock::now();
  while (workers_done < workers && seconds_since(stopped_at) < kStopGraceSeconds) {
    outbox.progress();
    if (!try_receive(&m)) {
      nap();
      continue;
    }
    const std::size_t r = static_cast<std::size_t>(m.source);
    if (m.tag == kTagRequest) outbox.post(bytes_vector(std::vector<std::int64_t>{}), m.source, kTagBatch);
    if (m.tag == kTagDone && !done[r]) {
      done[r] = true;
      ++workers_done;
    }
  }
  const std::int32_t final_code = code;
  for (int r = 1; r < ranks; ++r)
    if (done[static_cast<std::size_t>(r)]) outbox.post(bytes_of(final_code), r, kTagFinal);
  if (!outbox.flush(kStopGraceSeconds) && workers_done == workers) workers_done = -1;  // one stopped receiving
  if (workers_done < workers) {
    std::fprintf(stderr, "hmco run: %d of %d worker ranks did not answer (a rank died, or was killed)\n",
                 workers_done < 0 ? 1 : workers - workers_done, workers);
    std::fflush(stderr);
    setup.claim.reset();  // the journal is closed: give up the output before leaving without MPI_Finalize
    std::_Exit(code == kExitOk ? kExitFailure : code);  // MPI_Finalize would wait for them
  }
  return code;
}

// ---- ranks 1 … P−1 ----

int work(const RunArgs& args, const Study& study) {
  std::atomic<bool>& stop = stop_flag();
  RecordQueue finished(64);
  BatchInbox inbox;
  RankEngine engine(study, EngineOptions{args.threads, args.lanes}, inbox,
                    [&](RunRecord&& rec) { finished.push(std::move(rec)); }, stop, [&] { finished.producers_done(); });
  const std::int64_t lanes = lanes_of(args, study);
  bool asked = false, told_stop = false;
  Outbox outbox;
  constexpr std::size_t kRecordsInFlight = 64;  // records posted and not yet received by rank 0
  Message m;
  RunRecord rec;
  while (!finished.drained()) {
    bool busy = outbox.progress();
    if (!asked && !inbox.ended() && inbox.waiting() == 0 && !stop.load()) {
      outbox.post(bytes_of(lanes), 0, kTagRequest);
      asked = true;
    }
    while (try_receive(&m, 0)) {
      busy = true;
      if (m.tag == kTagBatch) {
        asked = false;
        std::vector<std::int64_t> batch(m.bytes.size() / sizeof(std::int64_t));
        if (!batch.empty()) std::memcpy(batch.data(), m.bytes.data(), batch.size() * sizeof(std::int64_t));
        if (batch.empty()) inbox.end();
        else inbox.put(std::move(batch));
      } else if (m.tag == kTagStop) {
        told_stop = true;
        stop.store(true);
        inbox.end();
      }
    }
    if (stop.load()) {
      inbox.end();
      finished.close();  // runs in flight are dropped, never half-sent
    }
    if (outbox.size() >= kRecordsInFlight) {
      if (!busy) nap();
    } else if (finished.pop_for(&rec, std::chrono::milliseconds(busy ? 0 : 1)) && !stop.load()) {
      outbox.post(results::encode_run_record(rec), 0, kTagRecord);
    }
  }
  engine.join();
  if (engine.error()) {
    std::string what = what_of(engine.error());
    outbox.post(std::vector<unsigned char>(what.begin(), what.end()), 0, kTagError);
  }
  WorkerSummary s;
  s.runs_done = engine.summary().runs_done;
  s.env_steps = engine.summary().env_steps;
  s.wall_seconds = engine.summary().wall_seconds;
  s.threads = engine.summary().threads_used;
  s.lanes = engine.summary().lanes_used;
  s.interrupted = stop.load() && !told_stop && !engine.error();
  outbox.post(bytes_of(s), 0, kTagDone);
  for (;;) {  // rank 0's verdict (mpirun ends this rank if rank 0 dies first)
    outbox.progress();
    if (!try_receive(&m, 0)) {
      nap();
      continue;
    }
    if (m.tag == kTagFinal) {
      outbox.flush(kStopGraceSeconds);
      return value_of<std::int32_t>(m.bytes);
    }
    if (m.tag == kTagStop) stop.store(true);
  }
}

// ---- start-up: rank 0 takes the output, every rank gets the resolved study from it ----

int mpi_run(const RunArgs& args, int rank, int ranks) {
  std::unique_ptr<RunSetup> setup;
  std::int64_t head[2] = {kExitOk, 0};  // exit code of the setup, length of the resolved config
  std::string toml;
  if (rank == 0) {
    try {
      setup = std::make_unique<RunSetup>(prepare_run(args));
      toml = setup->study.resolved_toml;
      head[1] = static_cast<std::int64_t>(toml.size());
    } catch (const CommandError& e) {
      std::fprintf(stderr, "hmco run: %s\n", e.what());
      head[0] = e.exit_code();
    }
  }
  MPI_Request request;
  MPI_Ibcast(head, 2, MPI_INT64_T, 0, MPI_COMM_WORLD, &request);
  wait_polling(&request);
  if (head[0] != kExitOk) return static_cast<int>(head[0]);
  toml.resize(static_cast<std::size_t>(head[1]));
  MPI_Ibcast(toml.data(), static_cast<int>(head[1]), MPI_CHAR, 0, MPI_COMM_WORLD, &request);
  wait_polling(&request);

  // Every worker rebuilds the study from rank 0's resolved config (the study file need not be on
  // its node) and checks it is the same study.
  Study study;
  std::int32_t problem = 0, any_problem = 0;
  if (rank != 0) {
    try {
      study = config::load_study_text(toml, {}, args.study_path);
      if (study.resolved_toml != toml) throw std::runtime_error("its config resolves differently on this rank");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hmco run: rank %d cannot rebuild the study from rank 0's config: %s\n", rank, e.what());
      problem = 1;
    }
  }
  MPI_Iallreduce(&problem, &any_problem, 1, MPI_INT32_T, MPI_MAX, MPI_COMM_WORLD, &request);
  wait_polling(&request);
  if (any_problem) {
    if (rank != 0) return kExitFailure;
    setup->journal.writer->close();
    if (const std::string unsafe = journal_unsafe(*setup); !unsafe.empty())
      std::fprintf(stderr, "hmco run: nothing was computed, and %s\n", unsafe.c_str());
    else
      std::fprintf(stderr, "hmco run: nothing was computed; %s is kept, resume with:\n  %s\n",
                   setup->files.journal.c_str(), setup->how_to_resume.c_str());
    return kExitFailure;
  }
  if (rank == 0) return coordinate(args, *setup, ranks);
  return work(args, study);
}

}  // namespace

bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

int mpi_run_command(const RunArgs& args) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // MPI only from the main thread
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int code = kExitOk;
  if (ranks == 1) {
    code = run_one_process(args);
  } else {
    install_stop_signals();
    try {
      code = mpi_run(args, rank, ranks);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hmco run: rank %d: %s\n", rank, e.what());
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, kExitFailure);
    }
  }
  MPI_Finalize();
  return code;
}

}  // namespace hmco::cli
