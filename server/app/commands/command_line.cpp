#include "command_line.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "curtain/config/load.hpp"
#include "curtain/util/seconds.hpp"

namespace curtain::app {

CLI::Validator seconds(bool positive) {
  return CLI::Validator(
      [positive](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        const bool number = end != text.c_str() && *end == '\0';
        if (number && std::isfinite(v) && (positive ? v > 0.0 : v >= 0.0) && v <= util::kMaxSeconds) return "";
        return std::string("expected seconds in ") + (positive ? "(0" : "[0") + ", 1e9], got " + text;
      },
      positive ? "SECONDS>0" : "SECONDS");
}

void add_config_options(CLI::App& cmd, std::string& config_path, std::vector<std::string>& sets) {
  cmd.add_option("--config", config_path, "TOML config file")->type_name("F");
  cmd.add_option("--set", sets, "override one key: section.key=value (value read as TOML)")
      ->type_name("K=V")
      ->allow_extra_args(false)
      ->take_all();
}

bool parse_grid(const std::string& text, int& w, int& h) {
  const auto x = text.find('x');
  if (x == std::string::npos) return false;
  try {
    std::size_t used = 0;
    w = std::stoi(text.substr(0, x), &used);
    if (used != x) return false;
    h = std::stoi(text.substr(x + 1), &used);
    if (used != text.size() - x - 1) return false;
  } catch (const std::exception&) {
    return false;
  }
  return w >= 2 && h >= 2 && w <= 4096 && h <= 4096;
}

Command add_check_config_command(CLI::App& cli) {
  struct Options {
    std::string path;
    std::vector<std::string> sets;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = cli.add_subcommand("check-config",
                                     "validate a config file: exit 0 when valid, 2 with F:LINE:COL: message when not");
  cmd->add_option("file", o->path, "config file")->required();
  cmd->add_option("--set", o->sets, "also apply overrides")->type_name("K=V");
  return Command{cmd, [o](util::Logger&, util::SignalWatch*) {
                   const config::LoadResult r = config::load(o->path, o->sets);
                   for (const auto& e : r.errors) std::fprintf(stderr, "%s\n", e.str().c_str());
                   if (r.ok()) std::fprintf(stderr, "%s: ok\n", o->path.c_str());
                   return r.ok() ? 0 : 2;
                 }};
}

Command add_config_command(CLI::App& cli) {
  struct Options {
    bool defaults = false, markdown = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = cli.add_subcommand("config", "print the configuration's documentation");
  cmd->add_flag("--print-defaults", o->defaults, "print a fully commented default config file");
  cmd->add_flag("--markdown", o->markdown, "print every key as a Markdown table");
  return Command{cmd, [o, cmd](util::Logger&, util::SignalWatch*) {
                   if (!o->defaults && !o->markdown) {
                     std::fprintf(stderr, "%s", cmd->help("curtain").c_str());
                     return 2;
                   }
                   std::cout << (o->markdown ? config::print_markdown_table() : config::print_defaults());
                   return 0;
                 }};
}

}  // namespace curtain::app
