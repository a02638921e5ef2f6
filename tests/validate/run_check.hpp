#pragma once
// Shared by the validate tests: run one check of the suite in a small scope, with a deliberately
// broken configuration in CheckContext::extra, and look for a failing case in its report.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

#include "fingerbench/validate/check.hpp"

namespace fingerbench::validate::test_support {

inline CheckResult run_scoped(std::string_view name, Overrides extra, Scope scope = Scope::Tiny,
                              const std::filesystem::path& scratch = {}) {
  const CheckInfo* check = find_check(name);
  EXPECT_NE(check, nullptr) << name;
  if (check == nullptr) return {};
  CheckContext ctx;
  ctx.scope = scope;
  ctx.jobs = 2;
  ctx.extra = std::move(extra);
  // Checks that run a child process (the SSE2 libm variant, sweeps) use the built executable.
  ctx.self_exe = std::filesystem::path(FINGERBENCH_BINARY_DIR) / "bench" / "fingerbench";
  ctx.scratch_dir = scratch;
  return run_check(*check, ctx);
}

inline bool any_failure_mentions(const CheckResult& r, const std::string& text) {
  for (const std::string& f : r.failures)
    if (f.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace fingerbench::validate::test_support
