#pragma once
// Letting libhdf5 parse an untrusted file only in a child process.
//
// A result file whose whole-file checksum (file_checksum.hpp) is valid is still untrusted input:
// anyone can change its bytes and recompute the CRC. libhdf5 does not survive every malformed
// structure — a changed byte in the global heap that holds the variable-length strings, in an object
// header or a B-tree can make it segfault or free memory twice — and no check of ours can rule that
// out before libhdf5 has parsed the structure. So every command that reads an HDF5 file it did not
// write itself (`hmco summarize`, `hmco merge`) parses it in a forked child: the child does the
// whole read and whatever is computed from it (the summary table, the records to copy) and sends
// the parent only the results, as messages through a pipe. If the child dies instead of finishing —
// a signal, a sanitizer's report, an exit without its final message — the parent reports a
// FormatError naming the file; libhdf5 never parses the file in the parent.
//
// Cost: one fork per file (about a millisecond) and the messages; the file itself is read once, in
// the child, and never copied (a summary sends its text, a merge one record per run).
#include <functional>
#include <string>
#include <string_view>

namespace hmco::results {

// Sends one message from the child to the parent; messages arrive whole and in order.
using SendToParent = std::function<void(std::string_view message)>;

// Runs `work(send)` in a child process and hands every message it sends to `receive` in the parent
// as it arrives (the child waits while the parent is busy, so a stream of records never piles up).
// Returns when the child has finished `work`. In the parent it throws
//   - FormatError (result_reader.hpp) with the message of a FormatError `work` threw, or naming
//     `path` and how the child ended when it died (crashed, killed by a signal, exited early);
//   - std::runtime_error with the what() of any other exception `work` threw (an I/O error, out of
//     memory), or when the child cannot be started;
//   - whatever `receive` throws, after the child has been killed and reaped.
// An interrupt (SIGINT) is left to the parent: the child ignores it and dies with its parent.
void in_reader_process(const std::string& path, const std::function<void(const SendToParent&)>& work,
                       const std::function<void(std::string_view message)>& receive);

}  // namespace hmco::results
