// A LanguageBackend whose programs are one joint target per line ("MOVEJ a b c ...").
#include <sstream>

#include "fake.hpp"
#include "sortcell/language_backend.hpp"

namespace sortcell::fakes {

class FakeLanguage final : public LanguageBackend {
 public:
  static ParamSpecs parameters() { return failure_params(); }

 protected:
  Status on_configure(const Context&, const Params& p) override {
    failures_.load(p);
    return failures_.check("configure");
  }
  Result<std::string> do_emit(const Intention& intention) override {
    if (auto s = failures_.check("emit"); !s) return s.error();
    return "# " + std::to_string(intention.tasks.size()) + " tasks\n";
  }
  Result<ExecutionMatrix> do_compile(const std::string& source, const std::string& file) override {
    if (auto s = failures_.check("compile"); !s) return s.error();
    ExecutionMatrix m;
    std::istringstream in(source);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      std::istringstream words(line);
      std::string word;
      if (!(words >> word) || word[0] == '#') continue;
      if (word != "MOVEJ") return make_error(Diagnostic{file, n, 1, "unknown command '" + word + "'"}.format());
      MatrixRow row;
      row.check_code = kCheckMove;
      row.source_line = n;
      double q;
      while (words >> q) row.joints.push_back(q);
      m.rows.push_back(row);
    }
    return m;
  }

 private:
  Failures failures_;
};

}  // namespace sortcell::fakes

SORTCELL_PLUGIN(sortcell::fakes::FakeLanguage, sortcell::LanguageBackend, "fake_language", "1.0.0",
                "test double: MOVEJ lines only; fail_on/throw_on");
