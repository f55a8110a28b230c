// The command-line convention of every gnep app (docs/cli.md): exit codes, argument parsing with
// one-line errors, validators that name the option and its range, `--json [FILE]`, and file
// checks whose messages name the file. One copy, used by every app.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace gnep::cli {

// Exit codes of every app (docs/cli.md).
enum Exit : int {
  kExitOk = 0,
  kExitIo = 1,          // an output could not be written, or the LCM provider not opened
  kExitUsage = 2,       // a bad option, or an input file (scenario, config, map) missing or invalid
  kExitNoPlan = 3,      // infeasible: no plan / no equilibrium
  kExitDeadline = 4,    // the deadline passed before a certified answer
  kExitCheckFailed = 5  // the run itself failed its check: collision, missed answers, bench gate
};

// Parses argv. Returns -1 to go on, else the exit code to return at once: 0 after --help, 2 after
// a usage error (one line "prog: message (see --help)" on stderr).
int parse(CLI::App& app, int argc, const char* const* argv);

// The one-line message of a parse error: "prog: message (see --help)".
std::string parse_error_line(const CLI::App& app, const CLI::ParseError& e);

// Prints "prog: message" on stderr (one line) and returns `code`.
int fail(const CLI::App& app, int code, const std::string& message);

// Validators with messages that give the range (never DBL_MAX as 309 digits) and refuse NaN.
CLI::Validator integer_in(long long lo, long long hi);
CLI::Validator real_in(double lo, double hi);          // finite, lo <= x <= hi; hi = inf allowed
CLI::Validator seed_value();                           // 0 .. 2^64 - 1, digits only (no "-1")

// `--json [FILE]`: alone, one JSON document on stdout; with FILE, the document goes there.
struct JsonTarget {
  bool enabled = false;
  std::string path;  // empty: stdout
  bool to_stdout() const noexcept { return enabled && path.empty(); }
  bool to_file() const noexcept { return enabled && !path.empty(); }
};
CLI::Option* add_json(CLI::App& app, JsonTarget* target, const std::string& what);

// "1.5", "inf" or "none" for a time budget [ms]; for messages.
std::string format_number(double x);

// Reads a JSON file. False with "PATH: reason" (a directory, cannot open, line/column of a syntax
// error, a number too large) in `error`; never throws.
bool read_json_file(const std::string& path, nlohmann::json* out, std::string* error);

// nlohmann's exception text without its "[json.exception.x.n] " prefix.
std::string json_message(const std::exception& e);

// An output file: its directory must exist and the file must be writable (it is created or
// truncated). False with "PATH: reason".
bool check_output_file(const std::string& path, std::string* error);
// Writes `text` to `path` and checks the write. False with "PATH: reason".
bool write_text_file(const std::string& path, const std::string& text, std::string* error);

// An output directory: used if it exists; created if only its last component is missing (never a
// deep tree). False with "PATH: reason" if it is a file or its parent does not exist.
bool prepare_output_dir(const std::string& path, std::string* error);

}  // namespace gnep::cli
