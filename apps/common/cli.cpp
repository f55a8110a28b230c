#include "cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <system_error>

namespace gnep::cli {

namespace fs = std::filesystem;

int parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << "\n";
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s\n", parse_error_line(app, e).c_str());
    return kExitUsage;
  }
  return -1;
}

std::string parse_error_line(const CLI::App& app, const CLI::ParseError& e) {
  std::string what = e.what();
  for (char& c : what)
    if (c == '\n') c = ' ';
  return app.get_name() + ": " + what + " (see --help)";
}

int fail(const CLI::App& app, int code, const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n') c = ' ';
  std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), line.c_str());
  return code;
}

std::string format_number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

CLI::Validator integer_in(long long lo, long long hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        errno = 0;
        char* end = nullptr;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        if (text.empty() || end == nullptr || *end != '\0' || errno == ERANGE || v < lo || v > hi)
          return "expected an integer in " + range + ", got '" + text + "'";
        return std::string();
      },
      "INT in " + range);
}

CLI::Validator real_in(double lo, double hi) {
  const std::string range =
      std::isinf(hi) ? ">= " + format_number(lo) : "in [" + format_number(lo) + ", " + format_number(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end == nullptr || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
          return "expected a finite number " + range + ", got '" + text + "'";
        return std::string();
      },
      "NUMBER " + range);
}

CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        errno = 0;
        char* end = nullptr;
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (digits) std::strtoull(text.c_str(), &end, 10);
        if (!digits || errno == ERANGE) return "expected an integer in 0..18446744073709551615, got '" + text + "'";
        return std::string();
      },
      "UINT64");
}

CLI::Option* add_json(CLI::App& app, JsonTarget* target, const std::string& what) {
  return app
      .add_option_function<std::string>(
          "--json",
          [target](const std::string& path) {
            target->enabled = true;
            target->path = path;
          },
          what + " (--json alone: stdout; --json FILE: that file)")
      ->expected(0, 1)
      ->type_name("[FILE]");
}

std::string json_message(const std::exception& e) {
  std::string what = e.what();
  if (what.rfind("[json.exception.", 0) == 0) {
    const std::size_t close = what.find("] ");
    if (close != std::string::npos) what = what.substr(close + 2);
  }
  return what;
}

bool read_json_file(const std::string& path, nlohmann::json* out, std::string* error) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    *error = path + ": is a directory, expected a JSON file";
    return false;
  }
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open (" + (fs::exists(path, ec) ? "permission denied" : "no such file") + ")";
    return false;
  }
  try {
    *out = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    *error = path + ": not valid JSON (" + json_message(e) + ")";
    return false;
  } catch (const std::exception& e) {
    *error = path + ": cannot read (" + std::string(e.what()) + ")";
    return false;
  }
  return true;
}

bool check_output_file(const std::string& path, std::string* error) {
  std::error_code ec;
  if (path.empty()) {
    *error = "an output file name is empty";
    return false;
  }
  if (fs::is_directory(path, ec)) {
    *error = path + ": is a directory, expected a file name";
    return false;
  }
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    *error = path + ": directory " + parent.string() + " does not exist";
    return false;
  }
  // Probe by opening for append; a file the probe created is removed again, so a run that fails
  // later leaves nothing behind.
  const bool existed = fs::exists(path, ec);
  bool ok;
  {
    std::ofstream probe(path, std::ios::app);
    ok = static_cast<bool>(probe);
  }
  if (!existed) fs::remove(path, ec);
  if (!ok) {
    *error = path + ": cannot write (permission denied?)";
    return false;
  }
  return true;
}

bool write_text_file(const std::string& path, const std::string& text, std::string* error) {
  if (!check_output_file(path, error)) return false;
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.flush();
  if (!out) {
    *error = path + ": write failed";
    return false;
  }
  return true;
}

bool prepare_output_dir(const std::string& path, std::string* error) {
  std::error_code ec;
  if (path.empty()) {
    *error = "the output directory name is empty";
    return false;
  }
  if (fs::exists(path, ec)) {
    if (!fs::is_directory(path, ec)) {
      *error = path + ": exists and is not a directory";
      return false;
    }
  } else {
    fs::path dir = fs::path(path).lexically_normal();
    if (!dir.has_filename()) dir = dir.parent_path();  // "out/" names "out"
    const fs::path parent = dir.parent_path();
    if (!parent.empty() && !fs::is_directory(parent, ec)) {
      *error = path + ": its parent " + parent.string() + " does not exist (only the last component is created)";
      return false;
    }
    if (!fs::create_directory(path, ec)) {
      *error = path + ": cannot create (" + ec.message() + ")";
      return false;
    }
  }
  const fs::path probe = fs::path(path) / ".gnep-write-probe";
  {
    std::ofstream p(probe);
    if (!p) {
      *error = path + ": cannot write into it (permission denied?)";
      return false;
    }
  }
  fs::remove(probe, ec);
  return true;
}

}  // namespace gnep::cli
