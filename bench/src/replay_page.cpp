#include "fingerbench/bench/replay_page.hpp"

#include <cstdlib>
#include <string_view>

#include "fingerbench/io/files.hpp"

namespace fingerbench::bench {
namespace {

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i]) << 16 |
                                              static_cast<unsigned char>(bytes[i + 1]) << 8 |
                                              static_cast<unsigned char>(bytes[i + 2]));
    for (int s = 18; s >= 0; s -= 6) out.push_back(kDigits[(n >> s) & 63]);
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    std::uint32_t n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i]) << 16);
    if (rest == 2) n |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1]) << 8);
    out.push_back(kDigits[(n >> 18) & 63]);
    out.push_back(kDigits[(n >> 12) & 63]);
    out.push_back(rest == 2 ? kDigits[(n >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

// A script's text inside <script>: it must not close the element early.
std::string script_text(const std::filesystem::path& file) {
  std::string text = io::read_text_file(file);
  if (text.find("</script") != std::string::npos)
    throw io::FileError(file.string() + ": contains '</script', cannot be inlined");
  return text;
}

std::string read_asset(const std::filesystem::path& file, std::string_view provider) {
  if (!std::filesystem::exists(file))
    throw io::FileError(file.string() + ": not found (" + std::string(provider) + ")");
  return script_text(file);
}

// Replaces each "@@NAME@@" of the template once, in order, without rescanning what was inserted.
std::string fill(const std::string& page, const std::filesystem::path& where,
                 std::initializer_list<std::pair<std::string_view, std::string>> parts) {
  std::string out;
  std::size_t at = 0;
  for (const auto& [name, text] : parts) {
    const std::string marker = "@@" + std::string(name) + "@@";
    const std::size_t found = page.find(marker, at);
    if (found == std::string::npos)
      throw io::FileError(where.string() + ": no " + marker + " placeholder");
    out.append(page, at, found - at);
    out += text;
    at = found + marker.size();
  }
  out.append(page, at);
  return out;
}

}  // namespace

std::filesystem::path three_js_dir() {
  if (const char* env = std::getenv("FINGERBENCH_THREE_DIR"); env != nullptr && *env != '\0')
    return env;
  return FINGERBENCH_THREE_DIR;
}

std::filesystem::path viewer_assets_dir() {
  if (const char* env = std::getenv("FINGERBENCH_DATA_DIR"); env != nullptr && *env != '\0')
    return std::filesystem::path(env) / "results/viewer";
  return std::filesystem::path(FINGERBENCH_SOURCE_DIR) / "results/viewer";
}

std::string replay_page_html(const ReplayFile& replay) {
  const std::filesystem::path three = three_js_dir();
  const std::filesystem::path assets = viewer_assets_dir();
  constexpr std::string_view kThree = "Debian package libjs-three; or set FINGERBENCH_THREE_DIR";
  const std::filesystem::path page_file = assets / "replay.html";
  std::string header = replay.header.dump();
  // "</" only occurs inside JSON strings, where "<\/" means the same.
  for (std::size_t p = header.find("</"); p != std::string::npos; p = header.find("</", p + 3))
    header.replace(p, 2, "<\\/");
  std::string title = replay.header.value("/trial/scenario"_json_pointer, std::string("trial"));
  for (char& c : title)
    if (c == '<' || c == '>' || c == '&') c = '_';
  return fill(
      io::read_text_file(page_file), page_file,
      {{"TITLE", title},
       {"THREE_JS", read_asset(three / "three.min.js", kThree)},
       {"ORBIT_CONTROLS_JS", read_asset(three / "examples/js/controls/OrbitControls.js", kThree)},
       {"REPLAY_HEADER", header},
       {"REPLAY_FRAMES", base64(replay.frames)},
       {"VIEWER_JS", read_asset(assets / "replay.js", "the fingerbench source tree")}});
}

std::filesystem::path write_replay_page(const std::filesystem::path& trial_dir,
                                        const std::filesystem::path& out) {
  const std::filesystem::path target = out.empty() ? trial_dir / "replay.html" : out;
  const std::string html = replay_page_html(read_replay(trial_dir / "replay.bin"));
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  io::write_text_file_atomically(target, html);
  return target;
}

std::string write_figure_replay(const std::filesystem::path& trial_dir) {
  if (!std::filesystem::exists(trial_dir / "replay.bin")) return "";
  try {
    write_replay_page(trial_dir);
    return " 3-D replay: replay.html beside the figure.";
  } catch (const std::exception& e) {
    return std::string(" No 3-D replay page: ") + e.what() + ".";
  }
}

}  // namespace fingerbench::bench
