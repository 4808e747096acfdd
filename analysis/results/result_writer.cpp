#include "analysis/results/result_writer.hpp"

#include <functional>
#include <stdexcept>

#include "analysis/results/fault_injection.hpp"
#include "analysis/results/file_checksum.hpp"
#include "analysis/results/h5_handle.hpp"
#include "analysis/results/record_check.hpp"
#include "analysis/results/result_layout.hpp"
#include "analysis/results/run_buffer.hpp"

namespace hmco::results {

// The layout writes, the buffer decides when; this is the API's policy: checks, poisoning, deletion.
struct ResultWriter::Impl {
  std::string path;
  FileId created;  // the file this writer created at `path`: the only one it ever deletes
  ResultLayout layout;
  RecordShape shape;
  RunBuffer buffer;
  std::string failure;  // non-empty after a failed write
  bool finished = false;

  Impl(const std::string& file_path, const Study& study, const RunMetadata& meta, const PrecisionCells* precision,
       FileId* made)
      : path(file_path), layout(file_path, study, meta, precision, made), shape(file_shape(study, precision)),
        buffer(layout.runs(), layout.block_runs()) {}

  RunBuffer::StretchSink sink() {
    return [this](std::int64_t first, const std::vector<const RunRecord*>& records) { layout.write_runs(first, records); };
  }
  void check(const RunRecord& r) const;
  void guard(const std::function<void()>& body);
};

void ResultWriter::Impl::check(const RunRecord& r) const {
  if (finished) throw std::logic_error("ResultWriter: write() after finish() (" + path + ")");
  std::string problem = record_problem(r, shape);
  if (problem.empty()) problem = buffer.problem(r.spec.run);
  if (!problem.empty()) throw std::invalid_argument("ResultWriter: " + problem);
}

// Runs a writing operation; a failure (disk full, I/O error) poisons the writer: nothing more is
// written, and the unfinished file is deleted when the writer goes.
void ResultWriter::Impl::guard(const std::function<void()>& body) {
  if (!failure.empty()) throw std::runtime_error(path + ": not written, an earlier write failed: " + failure);
  try {
    body();
  } catch (const std::invalid_argument&) {
    throw;  // a bad record: nothing was written
  } catch (const std::logic_error&) {
    throw;
  } catch (const std::exception& e) {
    failure = e.what();
    throw;
  }
}

ResultWriter::ResultWriter(const std::string& path, const Study& study, const RunMetadata& meta,
                           const PrecisionCells* precision) {
  const QuietHdf5Errors quiet;
  FileId made;
  try {
    impl_ = std::make_unique<Impl>(path, study, meta, precision, &made);
    impl_->created = made;
  } catch (const std::invalid_argument&) {
    throw;  // a bad study: nothing was created
  } catch (...) {
    // H5F_ACC_EXCL refused an existing file (`made` stays empty: it is not ours) or we created one.
    remove_if_same(path, made);
    throw;
  }
}

ResultWriter::~ResultWriter() {
  if (!impl_ || impl_->finished) return;
  const QuietHdf5Errors quiet;
  impl_->layout.close_quietly();
  remove_if_same(impl_->path, impl_->created);
}

void ResultWriter::write(const RunRecord& record) { write(RunRecord(record)); }

void ResultWriter::write(RunRecord&& record) {
  const QuietHdf5Errors quiet;
  Impl& w = *impl_;
  w.guard([&] {
    w.check(record);
    w.buffer.add(std::move(record), w.sink());
  });
}

bool ResultWriter::received(std::int64_t run) const { return impl_->buffer.received(run); }

void ResultWriter::finish(const RunMetadata& final_meta, bool allow_missing) {
  const QuietHdf5Errors quiet;
  Impl& w = *impl_;
  if (w.finished) throw std::logic_error("ResultWriter: finish() called twice (" + w.path + ")");
  const std::int64_t missing = w.buffer.missing_count();
  if (missing != 0 && !allow_missing) {
    const std::int64_t expected = w.buffer.received_count() + missing;
    throw std::runtime_error(w.path + ": " + std::to_string(missing) + " of " + std::to_string(expected) +
                             " runs missing (first missing: run " + std::to_string(w.buffer.first_missing()) + ")");
  }
  w.guard([&] {
    w.buffer.drain(w.sink());
    w.layout.write_final_attributes(final_meta);
    w.layout.close();
    inject_fault("stamp");
    stamp_file_checksum(w.path);
  });
  w.finished = true;
}

void ResultWriter::expect_runs(std::int64_t first, std::int64_t end) {
  RunBuffer& buffer = impl_->buffer;
  if (const std::string problem = buffer.range_problem(first, end); !problem.empty())
    throw std::invalid_argument("ResultWriter::expect_runs: " + problem);
  buffer.expect_runs(first, end);
}

std::int64_t ResultWriter::runs_received() const { return impl_->buffer.received_count(); }
const std::string& ResultWriter::path() const { return impl_->path; }
const FileId& ResultWriter::file_id() const { return impl_->created; }

}  // namespace hmco::results
