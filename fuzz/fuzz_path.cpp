// libFuzzer target 2: a whole path file, mgd::parseScene(text, "<dir>/fuzz.path") -- Material blocks,
// the Path block (settings, segments, Repeat ... End) and the scene checks before a run.
//
// Input: the path text, optionally followed by a line "%%table%%" and the text of a CSV table:
//
//     Material ... Done
//     Path ... Table t.csv ... Done
//     %%table%%
//     t_s,F11
//     0,1
//     1e-4,0.9
//
// Filesystem: a Table segment reads the CSV file it names, relative to the path file.  The target
// never lets that reach outside a private directory: the path file is named inside a fresh empty
// directory made with mkdtemp at start-up (under $TMPDIR or /tmp, removed at exit), and an input is
// skipped (returns -1, not added to the corpus) if any Table command names a file other than a
// plain name [A-Za-z0-9_-][A-Za-z0-9_.-]* -- no '/', no leading '.', no NUL -- so every table name
// resolves to an entry of that directory.  Before each run the target writes the input's table
// text to <dir>/t.csv (or removes t.csv when the input has none), so a run depends on its input
// only; any other name is a missing file (an InputError).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/io/scene.hpp"

namespace {

constexpr const char* kTarget = "fuzz_path";
constexpr const char* kTableName = "t.csv";
const std::string kTableMarker = "\n%%table%%\n";

/// The private directory, made on first use and removed at exit.  Held through a pointer that is
/// never freed, so the exit handler can still read it after static destructors have run.
const std::string& workDir() {
  static const std::string* dir = [] {
    std::error_code ec;
    std::string base = std::filesystem::temp_directory_path(ec).string();
    if (ec || base.empty()) base = "/tmp";
    std::string templ = base + "/mgd-fuzz-path-XXXXXX";
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr) {
      std::perror("fuzz_path: mkdtemp");
      std::abort();
    }
    return new std::string(buf.data());
  }();
  static const bool cleanupRegistered = [] {
    return std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(*dir, ignored);
    }) == 0;
  }();
  (void)cleanupRegistered;
  return *dir;
}

bool plainName(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

void checkScene(const mgd::Scene& s) {
  if (s.materials.empty()) mgd_fuzz::bug(kTarget, "scene parsed without a material");
  const mgd::MaterialSpec& m = s.material();
  if (m.id != s.path.materialId) mgd_fuzz::bug(kTarget, "the path drives a material that is not in the file");
  const mgd::PathSpec& p = s.path;
  if (p.segments.empty()) mgd_fuzz::bug(kTarget, "path parsed without segments");
  if (!(p.T0 > 0.0)) mgd_fuzz::bug(kTarget, "path parsed with a temperature <= 0 K");
  if (p.output.mode == mgd::OutputControl::Mode::Rows && p.output.rows < 2)
    mgd_fuzz::bug(kTarget, "path parsed with fewer than 2 output rows");
  if (p.output.mode == mgd::OutputControl::Mode::Times && p.output.times.empty())
    mgd_fuzz::bug(kTarget, "path parsed with 'Output times' and no time");
  for (const mgd::Segment& seg : p.segments) {
    if (!(seg.duration > 0.0)) mgd_fuzz::bug(kTarget, "a segment parsed with a duration <= 0 or NaN");
    if (seg.kind == mgd::SegmentKind::Table &&
        (seg.tableTime.size() < 2 || seg.tableF.size() != seg.tableTime.size() ||
         (!seg.tableTemperature.empty() && seg.tableTemperature.size() != seg.tableTime.size())))
      mgd_fuzz::bug(kTarget, "a Table segment parsed with inconsistent rows");
  }
  (void)p.duration();
  (void)p.hasShocks();
  (void)p.hasStressControl();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t marker = input.find(kTableMarker);
  const std::string text = marker == std::string::npos ? input : input.substr(0, marker + 1);
  const bool haveTable = marker != std::string::npos;
  const std::string table = haveTable ? input.substr(marker + kTableMarker.size()) : std::string{};

  const std::string& dir = workDir();
  const std::string fileName = dir + "/fuzz.path";
  std::vector<mgd_fuzz::Source> sources = {{fileName, mgd_fuzz::lineCount(text)}};

  // Screen the Table commands with the library's own lexer (parseScene lexes the same text the
  // same way, so these are exactly the names it would open).  A lexing error stops parseScene
  // before any file is touched.
  bool readsTable = false;
  try {
    for (const mgd::Command& c : mgd::lexCommands(text, fileName)) {
      if (!mgd::iequals(c.keyword, "Table") || c.args.empty()) continue;
      const std::string& name = c.args[0].text;
      if (!plainName(name)) return -1;
      sources.push_back({dir + "/" + name, name == kTableName ? mgd_fuzz::lineCount(table) : 0});
      readsTable = true;
    }
  } catch (const mgd::InputError&) {
  }
  if (readsTable) {
    const std::string tablePath = dir + "/" + kTableName;
    if (haveTable) {
      std::ofstream f(tablePath, std::ios::binary | std::ios::trunc);
      f << table;
      if (!f) mgd_fuzz::bug(kTarget, "cannot write " + tablePath);
    } else {
      std::remove(tablePath.c_str());
    }
  }

  mgd_fuzz::guarded(kTarget, sources, [&] { checkScene(mgd::parseScene(text, fileName)); });
  return 0;
}
