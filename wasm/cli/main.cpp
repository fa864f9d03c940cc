// spheremorph: the command line of the SphereMorph core.
//
//   spheremorph inspect FILE [--json]        what the loader sees in a character
//   spheremorph convert IN OUT.glb           round trip through the Character (GLB export)
//   spheremorph suggest-pairs A B            a major-joint pairing {"pairs": [[a, b], ...]}
//   spheremorph generate DIR                 writes the built-in characters DIR/<id>.glb
//   spheremorph bench [STAGE] [FILE...]      timings (see bench.h)
//
// FILE may be a .glb/.gltf path or builtin:<id> (biped, quadruped, hexapod). Any failure prints
// "error: <what, where>" on stderr and exits with status 2.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "bench.h"
#include "builtin/builtin.h"
#include "common/error.h"
#include "io/gltf_load.h"
#include "io/gltf_save.h"
#include "io/summary.h"
#include "pairing/suggest_pairs.h"

namespace {

constexpr const char* kUsage =
    "usage: spheremorph inspect FILE [--json] | convert IN OUT.glb | suggest-pairs A B | "
    "generate DIR | bench [load|generate] [FILE...]";

struct UsageError : sm::InputError {
  using sm::InputError::InputError;
};

sm::Character loadArgument(const std::string& arg) {
  const std::string prefix = "builtin:";
  if (arg.rfind(prefix, 0) == 0) {
    const std::string id = arg.substr(prefix.size());
    for (const sm::BuiltinInfo& b : sm::builtinCharacters())
      if (b.id == id) return b.make();
    throw sm::InputError("unknown built-in character '" + id + "'");
  }
  return sm::loadGltfFile(arg);
}

void printHuman(const nlohmann::json& s) {
  std::cout << s["name"].get<std::string>() << ": " << s["vertices"] << " vertices (welded), "
            << s["triangles"] << " triangles, " << s["joints"] << " joints\n"
            << "  pieces " << s["pieces"] << ", holes " << s["holes"] << ", non-manifold edges "
            << s["non_manifold_edges"] << ", genus " << s["genus"] << "\n"
            << "  materials " << s["materials"] << ", textures " << s["textures"]
            << ", accessories " << s["accessories"].size() << "\n  clips:";
  for (const auto& c : s["clips"]) std::cout << " " << c["name"].get<std::string>() << " (" << c["duration"] << " s)";
  std::cout << "\n";
  for (const auto& w : s["report"]["warnings"]) std::cout << "  warning: " << w.get<std::string>() << "\n";
}

int run(const std::vector<std::string>& args) {
  if (args.empty()) throw UsageError(kUsage);
  const std::string& cmd = args[0];
  if (cmd == "inspect") {
    bool json = false;
    std::string file;
    for (std::size_t i = 1; i < args.size(); ++i) {
      if (args[i] == "--json") json = true;
      else if (file.empty()) file = args[i];
      else throw UsageError("inspect takes one FILE (" + std::string(kUsage) + ")");
    }
    if (file.empty()) throw UsageError("inspect needs a FILE (" + std::string(kUsage) + ")");
    nlohmann::json s = sm::summarize(loadArgument(file));
    if (json) std::cout << s.dump() << "\n";
    else printHuman(s);
    return 0;
  }
  if (cmd == "convert") {
    if (args.size() != 3) throw UsageError("convert needs IN and OUT.glb (" + std::string(kUsage) + ")");
    sm::saveGlbFile(loadArgument(args[1]), args[2]);
    return 0;
  }
  if (cmd == "suggest-pairs") {
    if (args.size() != 3) throw UsageError("suggest-pairs needs A and B (" + std::string(kUsage) + ")");
    sm::Character a = loadArgument(args[1]);
    sm::Character b = loadArgument(args[2]);
    std::cout << sm::pairingToJson(sm::suggestPairs(a, b), a.skeleton, b.skeleton).dump() << "\n";
    return 0;
  }
  if (cmd == "generate") {
    if (args.size() != 2) throw UsageError("generate needs DIR (" + std::string(kUsage) + ")");
    std::error_code ec;
    std::filesystem::create_directories(args[1], ec);
    if (ec) throw sm::InputError("cannot create directory " + args[1] + ": " + ec.message());
    for (const sm::BuiltinInfo& b : sm::builtinCharacters()) {
      const std::string path = args[1] + "/" + b.id + ".glb";
      sm::saveGlbFile(b.make(), path);
      std::cout << path << "\n";
    }
    return 0;
  }
  if (cmd == "bench") return smcli::bench({args.begin() + 1, args.end()});
  throw UsageError("unknown command '" + cmd + "' (" + std::string(kUsage) + ")");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    return run(args);
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "error: unknown failure\n";
  }
  return 2;
}
