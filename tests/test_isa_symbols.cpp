// The per-ISA kernel objects must not share code. If two objects compiled with
// different -m flags define the same weak (inline, COMDAT) symbol, the linker keeps
// one arbitrary copy for all of them — for example an AVX-512-encoded helper called
// from the SSE2 path, which crashes on a CPU without AVX-512 (xsimd 8.1's
// __kernel_rem_pio2 is such a function; simd/xsimd_isolated.h renames it per ISA).
//
// Checked with nm on libvela.a (the archive next to the vela tool):
//  1. no global symbol (weak or not) is defined by two per-ISA objects;
//  2. no global symbol defined by a per-ISA object compiled above the x86-64 baseline
//     (sse41, avx2, avx512) is defined by any other object of the library.
// Allowed: DW.ref.__gxx_personality_v0 (a data word holding the address of the C++
// personality routine — the same bytes everywhere, no code), typeinfo (_ZTI, _ZTS) and
// the sanitizers' registration data (__asan*, __odr_asan*, __ubsan*). Explicit per-ISA
// instantiations are distinct symbols (their names contain the ISA tag), so they
// pass by construction.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::vector<std::string> kIsaObjects = {"kernels_scalar.cpp.o", "kernels_sse2.cpp.o",
                                              "kernels_sse41.cpp.o", "kernels_avx2.cpp.o",
                                              "kernels_avx512.cpp.o"};
const std::set<std::string> kAboveBaseline = {"kernels_sse41.cpp.o", "kernels_avx2.cpp.o",
                                              "kernels_avx512.cpp.o"};
const std::set<std::string> kAllowed = {"DW.ref.__gxx_personality_v0"};
// Data the compiler emits identically in every object, never code: typeinfo objects
// and names, and the sanitizers' registration records (in the ASan/UBSan CI build).
const std::vector<std::string> kAllowedPrefixes = {"_ZTI",    "_ZTS",       "__asan",
                                                   "___asan", "__odr_asan", "__ubsan"};

bool allowed(const std::string& name) {
  if (kAllowed.count(name)) return true;
  for (const std::string& p : kAllowedPrefixes)
    if (name.rfind(p, 0) == 0) return true;
  return false;
}

bool is_isa_object(const std::string& member) {
  for (const std::string& o : kIsaObjects)
    if (member == o) return true;
  return false;
}

// symbol -> objects defining it with external (or weak / unique) linkage, from
// `nm -A --defined-only` lines: "archive:member:address type name".
using Definitions = std::map<std::string, std::set<std::string>>;

Definitions parse_nm(const std::string& text) {
  Definitions defs;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string where, type, name;  // where = archive:member:address
    if (!(words >> where >> type >> name)) continue;
    const size_t address = where.rfind(':');
    const size_t archive = address == std::string::npos ? address : where.rfind(':', address - 1);
    if (archive == std::string::npos) continue;
    const std::string member = where.substr(archive + 1, address - archive - 1);
    const char t = type[0];
    const bool global = (t >= 'A' && t <= 'Z' && t != 'U') || t == 'u';
    if (global) defs[name].insert(member);
  }
  return defs;
}

std::vector<std::string> violations(const Definitions& defs) {
  std::vector<std::string> found;
  for (const auto& [name, members] : defs) {
    if (allowed(name)) continue;
    size_t isa = 0;
    bool above_baseline = false;
    for (const std::string& m : members) {
      isa += is_isa_object(m);
      above_baseline = above_baseline || kAboveBaseline.count(m);
    }
    if (isa >= 2 || (above_baseline && members.size() >= 2)) {
      std::string where;
      for (const std::string& m : members) where += " " + m;
      found.push_back(name + " defined in" + where);
    }
  }
  return found;
}

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  pclose(pipe);
  return out;
}

TEST(IsaSymbols, CheckerFlagsSharedWeakSymbolsAndAllowsDistinctOnes) {
  const std::string nm =
      "lib.a:kernels_sse2.cpp.o:0000 W _ZN5xsimd6detail17__kernel_rem_pio2EPdS1_iiiPKi\n"
      "lib.a:kernels_avx512.cpp.o:0000 W _ZN5xsimd6detail17__kernel_rem_pio2EPdS1_iiiPKi\n"
      "lib.a:kernels_avx2.cpp.o:0000 W only_avx2\n"
      "lib.a:context.cpp.o:0000 W only_avx2\n"
      "lib.a:kernels_sse2.cpp.o:0000 W shared_with_baseline\n"
      "lib.a:context.cpp.o:0000 W shared_with_baseline\n"
      "lib.a:kernels_sse2.cpp.o:0000 t local_helper\n"
      "lib.a:kernels_avx2.cpp.o:0000 t local_helper\n"
      "lib.a:kernels_sse2.cpp.o:0000 V DW.ref.__gxx_personality_v0\n"
      "lib.a:kernels_avx2.cpp.o:0000 V DW.ref.__gxx_personality_v0\n";
  const std::vector<std::string> v = violations(parse_nm(nm));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NE(v[0].find("__kernel_rem_pio2"), std::string::npos);
  EXPECT_NE(v[1].find("only_avx2"), std::string::npos);
}

TEST(IsaSymbols, NoPerIsaObjectSharesASymbol) {
  const std::filesystem::path lib = std::filesystem::path(VELA_CLI_PATH).parent_path() / "libvela.a";
  ASSERT_TRUE(std::filesystem::exists(lib)) << lib;
  const Definitions defs = parse_nm(run("nm -A --defined-only '" + lib.string() + "' 2>/dev/null"));
  // Not vacuous: every ISA object is in the archive and defines its kernel table.
  std::set<std::string> seen;
  for (const auto& [name, members] : defs)
    if (name.find("Kernels") != std::string::npos && name.find("5tableEv") != std::string::npos)
      seen.insert(members.begin(), members.end());
  for (const std::string& o : kIsaObjects) EXPECT_TRUE(seen.count(o)) << o << " missing from " << lib;
  std::string report;
  for (const std::string& v : violations(defs)) report += "  " + v + "\n";
  EXPECT_TRUE(report.empty()) << "symbols shared between ISA objects:\n" << report;
}

}  // namespace
