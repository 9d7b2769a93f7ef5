#pragma once

#include <string>

#include "sortcell/plugin.hpp"

namespace sortcell {

// Intention -> program source; source -> diagnostics or an execution matrix.
class LanguageBackend : public Plugin {
 public:
  static constexpr const char* kInterfaceId = "sortcell.LanguageBackend";
  static constexpr std::uint32_t kInterfaceVersion = 1;
  ~LanguageBackend() override;

  Result<std::string> emit(const Intention& intention) {
    return guarded("emit", [&] { return do_emit(intention); });
  }
  // Errors hold every diagnostic of the file, one `FILE:LINE:COL: error: ...` a line.
  Result<ExecutionMatrix> compile(const std::string& source, const std::string& file_name) {
    return guarded("compile", [&] { return do_compile(source, file_name); });
  }

 protected:
  virtual Result<std::string> do_emit(const Intention& intention) = 0;
  virtual Result<ExecutionMatrix> do_compile(const std::string& source,
                                             const std::string& file_name) = 0;
};

}  // namespace sortcell
