// Same bytes on any machine (#6): the CI-sized Solo-12 shoulder sampling and
// training, run under glibc CPU-feature masks (which change what libm's
// sin, exp, tanh ... return in their last bits) and several thread counts,
// must write the same dataset and model bytes, and those must be the
// committed reference (tests/data/reproducibility/solo12-shoulder-ci.json),
// which every machine has to reproduce (a mask only imitates a machine with
// fewer features).
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hycol/c_tables.hpp"
#include "test_support.hpp"

namespace {

using nlohmann::json;

const std::vector<std::string> kFiles = {"surface.npy", "train.npy", "validation.npy", "test.npy",
                                         "grid.npy",    "dataset.json", "mlp-4-8-1.json"};

std::vector<std::string> train_args(const std::string& dir, const std::string& threads) {
  return {"train",   hycol::test::solo12_config(),
          "--pair",  "FL_UPPER_LEG|base_link",
          "--model", "4,8,1",
          "-o",      dir,
          "--points", "3000",
          "--train", "20000",
          "--validation", "60000",
          "--test",  "200000",
          "--grid",  "128",
          "--cutoff", "0",
          "--restarts", "2",
          "--no-plots", "--threads", threads};
}

std::string fnv1a64(const std::string& bytes) {
  hycol::Fnv1a64 h;
  h.update(bytes);
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, h.value());
  return text;
}

struct Variant {
  std::string name, threads;
  std::vector<std::string> env;
};

TEST(Reproducibility, Solo12ShoulderCiSizedSameBytesUnderCpuMasksAndThreadCounts) {
  HYCOL_REQUIRE_SHARED();
  const std::string avx512 = "-AVX512F,-AVX512DQ,-AVX512VL,-AVX512BW,-AVX512CD";
  const std::vector<Variant> variants = {
      {"no mask, 2 threads", "2", {}},
      {"no AVX2/FMA/AVX-512, 1 thread", "1", {"GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4," + avx512}},
      {"SSE2 only, 3 threads", "3",
       {"GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX,-AVX2,-FMA,-FMA4,-SSE4_1,-SSE4_2,-SSSE3,-XOP," + avx512}},
  };
  std::vector<std::map<std::string, std::string>> outputs;
  for (const Variant& v : variants) {
    const std::string dir = hycol::test::temp_dir("repro");
    const auto r = hycol::test::run_cli(train_args(dir, v.threads), v.env);
    ASSERT_EQ(r.exit_code, 0) << v.name << ": " << r.err;
    std::map<std::string, std::string> files;
    for (const std::string& f : kFiles) {
      files[f] = hycol::test::read_file(dir + "/" + f);
      ASSERT_FALSE(files[f].empty()) << v.name << ": " << f << " missing";
    }
    outputs.push_back(std::move(files));
  }
  for (std::size_t i = 1; i < variants.size(); ++i)
    for (const std::string& f : kFiles)
      EXPECT_TRUE(outputs[i][f] == outputs[0][f]) << f << " differs between '" << variants[0].name << "' and '"
                                                  << variants[i].name << "'";

  // The committed reference: file hashes and the network's parameters.
  const std::string reference_path = hycol::test::data_path("reproducibility/solo12-shoulder-ci.json");
  const json reference = json::parse(hycol::test::read_file(reference_path), nullptr, false);
  ASSERT_TRUE(reference.is_object()) << reference_path << " is missing or not JSON";
  json actual = reference;
  for (const std::string& f : kFiles) actual["fnv1a64"][f] = fnv1a64(outputs[0][f]);
  const json model = json::parse(outputs[0]["mlp-4-8-1.json"]);
  actual["parameters"] = model.at("model_data").at("parameters");
  const std::string written = hycol::test::temp_dir("repro-reference") + "/solo12-shoulder-ci.json";
  std::ofstream(written) << actual.dump(2) << "\n";
  for (const std::string& f : kFiles)
    EXPECT_EQ(actual["fnv1a64"][f], reference["fnv1a64"][f])
        << f << " is not the committed reference's bytes; this run's reference: " << written;
  EXPECT_EQ(actual["parameters"], reference["parameters"]) << "this run's reference: " << written;
}

}  // namespace
