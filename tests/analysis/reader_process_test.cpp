// in_reader_process (analysis/results/reader_process.hpp): the child's messages arrive whole and in
// order; its FormatError stays one and its other errors are runtime errors; every way a child can
// die instead of finishing — the signals of a crash, an exit without the final message, a frame cut
// off — is a FormatError naming the file; a kill from outside is not the file's fault; and a parent
// whose receiver throws kills and reaps the child. The test process itself never crashes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/results/reader_process.hpp"
#include "analysis/results/result_reader.hpp"

namespace hmco::results {
namespace {

using ::testing::HasSubstr;

const std::string kPath = "/data/crafted.h5";

// The message of the exception in_reader_process throws for `work` ("" if none), prefixed with its kind.
std::string outcome(const std::function<void(const SendToParent&)>& work,
                    std::vector<std::string>* received = nullptr) {
  try {
    in_reader_process(kPath, work, [&](std::string_view m) {
      if (received) received->emplace_back(m);
    });
  } catch (const FormatError& e) {
    return std::string("FormatError: ") + e.what();
  } catch (const std::runtime_error& e) {
    return std::string("runtime_error: ") + e.what();
  }
  return "";
}

bool no_child_left() {
  errno = 0;
  return ::waitpid(-1, nullptr, WNOHANG) < 0 && errno == ECHILD;
}

TEST(ReaderProcess, MessagesArriveWholeAndInOrder) {
  std::vector<std::string> got;
  const std::string big(3 << 20, 'x');  // larger than the pipe and the read piece
  EXPECT_EQ(outcome([&](const SendToParent& send) {
              send("first");
              send("");
              send(big);
              send(std::string("\0binary\0", 8));
            }, &got), "");
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0], "first");
  EXPECT_EQ(got[1], "");
  EXPECT_EQ(got[2], big);
  EXPECT_EQ(got[3], std::string("\0binary\0", 8));
  EXPECT_TRUE(no_child_left());
}

TEST(ReaderProcess, ErrorsOfTheWorkKeepTheirKind) {
  EXPECT_EQ(outcome([](const SendToParent&) { throw FormatError(kPath + ": variable 'theta' missing"); }),
            "FormatError: " + kPath + ": variable 'theta' missing");
  EXPECT_EQ(outcome([](const SendToParent&) { throw std::runtime_error("read: Input/output error"); }),
            "runtime_error: read: Input/output error");
  EXPECT_EQ(outcome([](const SendToParent&) { throw std::bad_alloc(); }), "runtime_error: out of memory");
  EXPECT_EQ(outcome([](const SendToParent&) { throw 7; }), "runtime_error: unknown error");
  EXPECT_TRUE(no_child_left());
}

// A crash of the child (what libhdf5 does on some malformed structures) is the file's fault.
TEST(ReaderProcess, ADyingChildIsAFormatErrorNamingTheFile) {
  struct Case {
    const char* name;
    std::function<void(const SendToParent&)> work;
    const char* how;
  };
  const std::vector<Case> cases = {
      {"segfault", [](const SendToParent&) { ::raise(SIGSEGV); }, "signal 11"},
      {"bus error", [](const SendToParent&) { ::raise(SIGBUS); }, "signal 7"},
      {"abort with a message", [](const SendToParent&) {
         std::fputs("free(): double free detected in tcache 2\n", stderr);
         std::abort();
       }, "signal 6, Aborted: free(): double free detected in tcache 2"},
      {"floating point", [](const SendToParent&) { ::raise(SIGFPE); }, "signal 8"},
      {"exit without an answer", [](const SendToParent&) { ::_exit(3); }, "exit status 3"},
      {"exit 0 without an answer", [](const SendToParent&) { ::_exit(0); }, "exit status 0"},
      {"crash after messages", [](const SendToParent& send) {
         send("a record");
         ::raise(SIGSEGV);
       }, "signal 11"},
  };
  for (const Case& c : cases) {
    const std::string what = outcome(c.work);
    EXPECT_THAT(what, HasSubstr("FormatError: " + kPath + ": libhdf5 failed while parsing the file (")) << c.name;
    EXPECT_THAT(what, HasSubstr(c.how)) << c.name;
    EXPECT_THAT(what, HasSubstr("malformed although its checksum matches")) << c.name;
  }
  EXPECT_TRUE(no_child_left());
}

// A frame whose payload never fully arrives (the child died while sending it) is not delivered.
TEST(ReaderProcess, AFrameCutOffIsNotDelivered) {
  std::vector<std::string> got;
  const std::string what = outcome([](const SendToParent& send) {
    send("whole");
    const unsigned char header[9] = {'M', 100, 0, 0, 0, 0, 0, 0, 0};  // claims 100 bytes, sends 3
    for (int fd = 3; fd < 1024; ++fd) {
      if (::fcntl(fd, F_GETFD) < 0) continue;
      struct stat st {};
      if (::fstat(fd, &st) == 0 && S_ISFIFO(st.st_mode)) {
        [[maybe_unused]] ssize_t n = ::write(fd, header, sizeof header);
        n = ::write(fd, "abc", 3);
      }
    }
    ::_exit(0);
  }, &got);
  EXPECT_THAT(what, HasSubstr("FormatError: " + kPath + ": libhdf5 failed"));
  EXPECT_EQ(got, std::vector<std::string>{"whole"});
}

TEST(ReaderProcess, AKillFromOutsideIsNotTheFilesFault) {
  for (const int s : {SIGTERM, SIGKILL, SIGHUP}) {
    const std::string what = outcome([s](const SendToParent&) { ::raise(s); });
    EXPECT_THAT(what, HasSubstr("runtime_error: " + kPath + ": the process reading it was stopped (signal " +
                                std::to_string(s)))
        << s;
  }
}

TEST(ReaderProcess, AThrowingReceiverKillsTheChild) {
  int received = 0;
  try {
    in_reader_process(
        kPath,
        [](const SendToParent& send) {
          for (;;) send("record");  // would never end on its own
        },
        [&](std::string_view) {
          if (++received == 3) throw std::invalid_argument("the writer refused the record");
        });
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "the writer refused the record");
  }
  EXPECT_EQ(received, 3);
  EXPECT_TRUE(no_child_left());
}

// The child ignores an interrupt: Ctrl-C is the parent's to handle (the terminal signals both).
TEST(ReaderProcess, TheChildLeavesSigintToTheParent) {
  std::vector<std::string> got;
  EXPECT_EQ(outcome([](const SendToParent& send) {
              ::raise(SIGINT);
              send("still here");
            }, &got), "");
  EXPECT_EQ(got, std::vector<std::string>{"still here"});
}

}  // namespace
}  // namespace hmco::results
