// The spheremorph command line, run as a process: its JSON contracts and its error contract
// ("error: <what, where>" on stderr, exit status 2, never a crash or a hang).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

// One directory per test process: ctest runs the tests of this file in parallel processes, which
// must not write one another's stderr.txt or tiny.gltf.
std::filesystem::path testDir() {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("spheremorph-cli-test-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

CliRun run(const std::string& args) {
  const std::string errFile = (testDir() / "stderr.txt").string();
  const std::string cmd = "timeout 120 " + std::string(SM_CLI) + " " + args + " 2>" + errFile;
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(errFile);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

std::string tempPath(const std::string& name) { return (testDir() / name).string(); }

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(Cli, InspectJsonHasTheContractFields) {
  const std::string file = tempPath("tiny.gltf");
  writeFile(file, smtest::tinyGltf());
  CliRun r = run("inspect " + file + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"vertices", "triangles", "joints", "pieces", "holes", "non_manifold_edges",
                          "genus", "clips", "materials", "textures", "accessories"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["vertices"], 4);
  EXPECT_EQ(j["triangles"], 4);
  EXPECT_EQ(j["joints"], 2);
  EXPECT_EQ(j["pieces"], 1);
  EXPECT_EQ(j["genus"], 0);
  ASSERT_EQ(j["clips"].size(), 1u);
  EXPECT_EQ(j["clips"][0]["name"], "Wave");
  EXPECT_DOUBLE_EQ(j["clips"][0]["duration"].get<double>(), 1.0);
}

TEST(Cli, ConvertWritesALoadableGlb) {
  const std::string in = tempPath("tiny.gltf"), out = tempPath("tiny.glb");
  writeFile(in, smtest::tinyGltf());
  ASSERT_EQ(run("convert " + in + " " + out).status, 0);
  CliRun r = run("inspect " + out + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["vertices"], 4);
}

TEST(Cli, SuggestPairsPrintsThePairingFormat) {
  CliRun r = run("suggest-pairs builtin:biped builtin:quadruped");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["pairs"].is_array());
  ASSERT_GE(j["pairs"].size(), 5u);
  for (const auto& p : j["pairs"]) {
    ASSERT_EQ(p.size(), 2u);
    EXPECT_TRUE(p[0].is_string() && p[1].is_string());
  }
  EXPECT_EQ(j["pairs"][0][0], "Hips");
}

TEST(Cli, CheckPairsPrintsTheMajorTreeOrRefusesNamingThePair) {
  const std::string pairs = std::string(SM_PAIRS_DIR) + "/quadruped-hexapod.json";
  CliRun r = run("check-pairs builtin:quadruped builtin:hexapod --pairs " + pairs);
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["pairs"], 11);
  ASSERT_EQ(j["major_tree"].size(), 11u);
  EXPECT_EQ(j["major_tree"][0]["a"], "Hips");
  EXPECT_TRUE(j["major_tree"][0]["parent"].is_null());
  EXPECT_EQ(j["major_tree"][4]["parent"], nlohmann::json::array({"FrontUpperLeg.L", "FrontFemur.L"}));
  // Ancestry broken: the quadruped's head paired with a leg of the hexapod, under its femur.
  const std::string bad = tempPath("bad-pairs.json");
  writeFile(bad, R"({"pairs": [["Hips", "Body"], ["FrontUpperLeg.L", "FrontFemur.L"], ["Head", "FrontTibia.L"]]})");
  r = run("check-pairs builtin:quadruped builtin:hexapod --pairs " + bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err, "error: pair (Head, FrontTibia.L): FrontFemur.L is an ancestor of FrontTibia.L in "
                   "B's segment tree but FrontUpperLeg.L is not an ancestor of Head in A's\n");
}

TEST(Cli, AlignJsonHasTheContractFieldsAndWritesBothCharactersSpheres) {
  const std::string pairs = tempPath("root-and-head.json");
  writeFile(pairs, R"({"pairs": [["Hips", "Hips"], ["Head", "Head"]]})");
  const std::string out = tempPath("aligned.glb");
  std::filesystem::remove(out);
  // The page's default pair: the quadruped and hexapod by root and head took 77 s alone, too near
  // run()'s 120 s guard on a loaded two-core machine; their alignment is covered by
  // AlignCharacters and the corpus cases.
  CliRun r = run("align builtin:biped builtin:quadruped --pairs " + pairs + " --alpha 0.7 --json --spheres " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"major_spheres", "inverted_after_merge", "inverted_after_alignment", "boundary_gap_max",
                          "seconds", "spheres"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["alpha"], 0.7);
  EXPECT_EQ(j["major_spheres"], 2);
  EXPECT_EQ(j["inverted_after_merge"], 0);
  EXPECT_EQ(j["inverted_after_alignment"], 0);
  EXPECT_LT(j["boundary_gap_max"].get<double>(), 1e-9);
  ASSERT_EQ(j["spheres"].size(), 2u);
  for (const auto& s : j["spheres"])
    for (const char* key : {"joint_a", "joint_b", "cost", "bone_axis_angle", "rbf_max_displacement"})
      EXPECT_TRUE(s.contains(key)) << key;
  std::ifstream f(out, std::ios::binary);
  const std::string glb(std::istreambuf_iterator<char>(f), {});
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  for (const char* node : {"\"name\":\"A:Hips\"", "\"name\":\"B:Hips\"", "\"name\":\"A:Head\"", "\"name\":\"B:Head\""})
    EXPECT_NE(glb.find(node), std::string::npos) << node;
}

TEST(Cli, UnnamedJointsArePairedByNodeIndex) {
  const std::string path = smtest::corpusFile("cesium_man.glb");
  SM_REQUIRE_CORPUS(path);
  CliRun r = run("suggest-pairs builtin:biped " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["pairs"].empty());
  for (const auto& p : j["pairs"]) EXPECT_EQ(p[1].get<std::string>().front(), '#') << p.dump();
}

TEST(Cli, GenerateIsDeterministic) {
  const std::string a = tempPath("gen-a"), b = tempPath("gen-b");
  ASSERT_EQ(run("generate " + a).status, 0);
  ASSERT_EQ(run("generate " + b).status, 0);
  for (const char* id : {"biped", "quadruped", "hexapod"}) {
    std::ifstream fa(a + "/" + id + ".glb", std::ios::binary), fb(b + "/" + id + ".glb", std::ios::binary);
    std::string sa(std::istreambuf_iterator<char>(fa), {}), sb(std::istreambuf_iterator<char>(fb), {});
    EXPECT_GT(sa.size(), 1000u) << id;
    EXPECT_TRUE(sa == sb) << id << " differs between two runs";
  }
}

TEST(Cli, ParamJsonHasTheContractFieldsAndWritesTheSpheres) {
  const std::string out = tempPath("spheres.glb");
  std::filesystem::remove(out);
  CliRun r = run("param builtin:biped --json --spheres " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "hierarchical");
  for (const char* key : {"spheres", "inverted", "area_within_2", "area_within_1", "area_median_abs", "angle_mean_abs",
                          "seconds", "triangles_per_second"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["inverted"], 0);
  ASSERT_GT(j["spheres"].size(), 1u);
  for (const auto& s : j["spheres"])
    for (const char* key : {"joint", "vertices", "triangles", "inverted", "area_within_2", "angle_mean_abs"})
      EXPECT_TRUE(s.contains(key)) << key;
  // The spheres file: one named node per sphere, unit positions, the bind positions beside them.
  std::ifstream f(out, std::ios::binary);
  const std::string glb(std::istreambuf_iterator<char>(f), {});
  ASSERT_GT(glb.size(), 1000u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_NE(glb.find("_POSITION_3D"), std::string::npos);
  EXPECT_NE(glb.find("\"name\":\"Hips\""), std::string::npos);
  CliRun single = run("param builtin:biped --single-sphere --json");
  ASSERT_EQ(single.status, 0) << single.err;
  const nlohmann::json s = nlohmann::json::parse(single.out);
  EXPECT_EQ(s["mode"], "single-sphere");
  EXPECT_EQ(s["spheres"].size(), 1u);
  EXPECT_EQ(s["inverted"], 0);
}

void expectError(const std::string& args, const std::string& fragment) {
  CliRun r = run(args);
  EXPECT_EQ(r.status, 2) << args;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << ": " << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << args << ": " << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
}

TEST(Cli, FailuresPrintOneErrorLineAndExitTwo) {
  const std::string junk = tempPath("junk.glb");
  writeFile(junk, "this is not a model");
  expectError("inspect " + junk + " --json", "not glTF: junk.glb");
  expectError("inspect /nonexistent/file.glb", "cannot open /nonexistent/file.glb");
  expectError("inspect", "inspect needs a FILE");
  expectError("frobnicate", "unknown command 'frobnicate'");
  expectError("", "usage");
  expectError("suggest-pairs builtin:biped", "suggest-pairs needs A and B");
  expectError("check-pairs builtin:biped builtin:biped", "check-pairs needs A, B and --pairs P.json");
  expectError("check-pairs builtin:biped builtin:biped --pairs " + junk, "not valid JSON");
  expectError("inspect builtin:dragon", "unknown built-in character 'dragon'");
  expectError("align builtin:biped builtin:biped", "align needs A, B and --pairs P.json");
  expectError("align builtin:biped builtin:biped --pairs " + junk, "not valid JSON");
  expectError("align builtin:biped builtin:biped --pairs x.json --alpha high", "--alpha needs a number, not 'high'");
  expectError("morph builtin:biped builtin:biped", "morph needs A, B and --pairs P.json");
  expectError("morph builtin:biped builtin:biped --pairs " + junk + " -o out.glb", "not valid JSON");
  expectError("morph builtin:biped --pairs x.json -o", "morph takes A, B, --pairs P.json");
  smtest::TinyGltfOptions o;
  o.skin = false;
  const std::string still = tempPath("still.gltf");
  writeFile(still, smtest::tinyGltf(o));
  expectError("inspect " + still, "no skin");
  const std::string in = tempPath("tiny.gltf");
  writeFile(in, smtest::tinyGltf());
  expectError("convert " + in + " /nonexistent/dir/out.glb", "cannot write /nonexistent/dir/out.glb");
}

}  // namespace
