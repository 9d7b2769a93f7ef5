// sortcell plugins [--params NAME]: every plugin found, or one plugin's parameters.
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "sortcell/kernel/loader.hpp"

namespace sortcell::cli {
namespace {

void print_params(const PluginInfo& info) {
  std::cout << info.name << " " << info.version << " (" << info.interface_id << " v"
            << info.interface_version << ")\n"
            << "  " << info.description << "\n  " << info.path.string() << "\n";
  if (info.parameters.empty()) {
    std::cout << "  no parameters\n";
    return;
  }
  for (const auto& p : info.parameters) {
    std::cout << "  " << std::left << std::setw(24) << p.name << " " << std::setw(16)
              << to_string(p.type) << " ";
    if (p.type == ParamType::Node)
      std::cout << "optional";
    else if (p.default_value)
      std::cout << "default " << format_value(*p.default_value);
    else
      std::cout << "required";
    if (p.min || p.max)
      std::cout << ", range [" << (p.min ? std::to_string(*p.min) : "-inf") << ", "
                << (p.max ? std::to_string(*p.max) : "inf") << "]";
    if (!p.choices.empty()) {
      std::cout << ", one of:";
      for (const auto& c : p.choices) std::cout << " " << c;
    }
    std::cout << "\n      " << p.description << "\n";
  }
}

}  // namespace

void add_plugins_command(CLI::App& root) {
  auto* cmd = root.add_subcommand("plugins", "List every plugin found, with interface, version and path");
  auto params = std::make_shared<std::string>();
  auto untrusted = std::make_shared<bool>(false);
  cmd->add_option("--params", *params, "Print the declared parameters of the plugin NAME");
  cmd->add_flag("--allow-untrusted", *untrusted, "Also load world-writable plugin files");
  cmd->callback([params, untrusted] {
    const auto policy = kernel::default_search_policy(*untrusted);
    if (!params->empty()) {
      auto lib = kernel::find_plugin(*params, {}, policy);
      if (!lib) return finish(user_error(lib.error()));
      print_params((*lib)->info());
      return finish(kExitDone);
    }
    const auto listing = kernel::list_plugins(policy);
    std::cout << std::left << std::setw(18) << "NAME" << std::setw(26) << "INTERFACE"
              << std::setw(10) << "VERSION" << "PATH\n";
    for (const auto& lib : listing.plugins) {
      const auto& i = lib->info();
      std::cout << std::setw(18) << i.name << std::setw(26)
                << (i.interface_id + " v" + std::to_string(i.interface_version)) << std::setw(10)
                << i.version << i.path.string() << "\n";
    }
    for (const auto& problem : listing.problems) std::cerr << "sortcell: warning: " << problem << "\n";
    if (policy.folders.empty()) std::cerr << "sortcell: warning: no plugin folders (set SORTCELL_PLUGIN_PATH)\n";
    finish(kExitDone);
  });
}

}  // namespace sortcell::cli
