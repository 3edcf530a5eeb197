#include "planner/sim/model_source.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "planner/base/hash.h"
#include "planner/sim/mujoco_handle.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path, const std::string& context) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(context + "cannot read MJCF file " + path.string());
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// The `file` attributes of the <include> elements of an MJCF text, in document order, outside
// comments and CDATA sections.
std::vector<std::string> IncludedFiles(const std::string& xml, const std::string& name) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      const std::size_t end = xml.find("-->", i + 4);
      if (end == std::string::npos) break;
      i = end + 3;
      continue;
    }
    if (xml.compare(i, 9, "<![CDATA[") == 0) {
      const std::size_t end = xml.find("]]>", i + 9);
      if (end == std::string::npos) break;
      i = end + 3;
      continue;
    }
    const std::size_t close = xml.find('>', i);
    if (close == std::string::npos) break;
    const bool include = xml.compare(i, 8, "<include") == 0 && i + 8 < xml.size() &&
                         (std::isspace(static_cast<unsigned char>(xml[i + 8])) || xml[i + 8] == '/' || xml[i + 8] == '>');
    if (include) {
      const std::string tag = xml.substr(i, close - i);
      std::size_t a = 0;
      bool found = false;
      while ((a = tag.find("file", a)) != std::string::npos) {
        const bool starts = std::isspace(static_cast<unsigned char>(tag[a - 1]));
        std::size_t eq = a + 4;
        while (eq < tag.size() && std::isspace(static_cast<unsigned char>(tag[eq]))) ++eq;
        if (starts && eq < tag.size() && tag[eq] == '=') {
          std::size_t q = eq + 1;
          while (q < tag.size() && std::isspace(static_cast<unsigned char>(tag[q]))) ++q;
          const std::size_t end = q < tag.size() ? tag.find(tag[q], q + 1) : std::string::npos;
          if (q >= tag.size() || (tag[q] != '"' && tag[q] != '\'') || end == std::string::npos) break;
          out.push_back(tag.substr(q + 1, end - q - 1));
          found = true;
          break;
        }
        a += 4;
      }
      if (!found) throw std::runtime_error(name + ": an <include> without a quoted 'file' attribute");
    }
    i = close + 1;
  }
  return out;
}

void Collect(const fs::path& dir, const std::string& relative, const std::string& context, std::set<std::string>* seen,
             std::vector<MjcfFile>* files) {
  const fs::path path = (dir / relative).lexically_normal();
  if (!seen->insert(path.string()).second) return;
  MjcfFile f{relative, ReadText(path, context)};
  const std::vector<std::string> includes = IncludedFiles(f.text, path.string());
  files->push_back(std::move(f));
  for (const std::string& inc : includes) {
    Collect(dir, inc, path.string() + ": <include file=\"" + inc + "\">: ", seen, files);
  }
}

}  // namespace

std::string ModelFingerprint(const mjModel& m) {
  const int size = mj_sizeModel(&m);
  std::vector<unsigned char> buffer(static_cast<std::size_t>(size));
  mj_saveModel(&m, nullptr, buffer.data(), size);
  return HexDigest(Fnv1a64(buffer.data(), buffer.size()));
}

std::vector<MjcfFile> ReadMjcfFiles(const std::string& mjcf_path) {
  const fs::path main(mjcf_path);
  std::set<std::string> seen;
  std::vector<MjcfFile> files;
  Collect(main.parent_path(), main.filename().string(), "", &seen, &files);
  return files;
}

ModelSource LoadModelSource(const std::string& mjcf_path) {
  ModelSource out;
  out.mjcf_path = mjcf_path;
  out.fingerprint = ModelFingerprint(*LoadMjcfFile(mjcf_path));
  out.files = ReadMjcfFiles(mjcf_path);
  return out;
}

ModelSource ScenarioModelSource(const Scenario& s) {
  try {
    return LoadModelSource(s.config().mjcf_path);
  } catch (const std::runtime_error& e) {
    throw ScenarioError(s.config().ini_path + ": field 'scenario.mjcf': " + e.what());
  }
}

}  // namespace rcap
