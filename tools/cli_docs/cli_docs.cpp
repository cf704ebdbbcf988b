#include "cli_docs.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

namespace rig::cli_docs {
namespace {

// roff text: backslashes and hyphens escaped, a leading '.' or '\'' made literal.
std::string roff(const std::string& s) {
  std::string out;
  bool line_start = true;
  for (char c : s) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\') out += "\\e";
    else if (c == '-') out += "\\-";
    else out += c;
    line_start = c == '\n';
  }
  return out;
}

bool visible(const CLI::Option* o) { return !o->get_group().empty(); }

std::vector<const CLI::App*> commands_of(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App* s) { return !s->get_name().empty() && !s->get_group().empty(); });
}

bool takes_value(const CLI::Option* o) { return o->get_expected_max() != 0; }  // flags expect 0

std::string value_name(const CLI::Option* o) {
  std::string t = o->get_type_name();
  return t.empty() ? "VALUE" : t;
}

// ".TP" entries for the options of one app (named ones; positionals in the synopsis).
void man_options(std::ostringstream& m, const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (!visible(o) || o->get_positional()) continue;
    m << ".TP\n\\fB" << roff(o->get_name(false, true)) << "\\fR";
    if (takes_value(o)) m << " \\fI" << roff(value_name(o)) << "\\fR";
    m << "\n" << roff(o->get_description());
    if (o->get_required()) m << " (required)";
    m << "\n";
  }
}

std::string positionals(const CLI::App& app) {
  std::string s;
  for (const CLI::Option* o : app.get_options())
    if (visible(o) && o->get_positional())
      s += (o->get_required() ? " \\fI" : " [\\fI") + roff(o->get_name()) + (o->get_required() ? "\\fR" : "\\fR]");
  return s;
}

void man_footer(std::ostringstream& m, const std::string& footer) {
  if (footer.empty()) return;
  m << ".PP\n.nf\n" << roff(footer) << "\n.fi\n";
}

void man_commands(std::ostringstream& m, const CLI::App& app, const std::string& path) {
  for (const CLI::App* c : commands_of(app)) {
    const std::string name = path + " " + c->get_name();
    m << ".SS \"" << roff(name) << "\"\n" << roff(name) << " [\\fIOPTIONS\\fR]" << positionals(*c)
      << (commands_of(*c).empty() ? "" : " \\fICOMMAND\\fR") << "\n.PP\n" << roff(c->get_description()) << "\n";
    man_options(m, *c);
    man_footer(m, c->get_footer());
    man_commands(m, *c, name);
  }
}

// One "case" arm of the completion: the commands, options and value-taking options at
// `path` (" specimen add"), then the arms of the commands below it.
void completion_arms(std::ostringstream& b, const CLI::App& app, const std::string& path) {
  std::string subs, opts, vopts;
  for (const CLI::App* c : commands_of(app)) subs += (subs.empty() ? "" : " ") + c->get_name();
  for (const CLI::Option* o : app.get_options()) {
    if (!visible(o) || o->get_positional()) continue;
    for (const auto& n : o->get_lnames()) {
      opts += " --" + n;
      if (takes_value(o)) vopts += " --" + n;
    }
    for (const auto& n : o->get_snames()) {
      opts += " -" + n;
      if (takes_value(o)) vopts += " -" + n;
    }
  }
  b << "    \"" << path << "\") subs=\"" << subs << "\"; opts=\"" << opts.substr(opts.empty() ? 0 : 1) << "\"; vopts=\""
    << vopts << " \" ;;\n";
  for (const CLI::App* c : commands_of(app)) completion_arms(b, *c, path + " " + c->get_name());
}

std::string shell_name(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f.flush()) throw std::runtime_error("cannot write " + path);
}

}  // namespace

std::string man_page(const CLI::App& app, const ManInfo& info) {
  std::string upper;
  for (char c : info.program) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  std::ostringstream m;
  m << ".\\\" Generated from " << info.program << "'s command line (tools/cli_docs); do not edit.\n"
    << ".TH " << roff(upper) << " 1 \"\" \"SoilRig " << roff(info.version) << "\" \"SoilRig manual\"\n"
    << ".SH NAME\n" << roff(info.program) << " \\- " << roff(app.get_description()) << "\n"
    << ".SH SYNOPSIS\n.B " << roff(info.program) << "\n[\\fIOPTIONS\\fR]" << positionals(app)
    << (commands_of(app).empty() ? "" : " \\fICOMMAND\\fR [\\fICOMMAND OPTIONS\\fR]") << "\n"
    << ".SH DESCRIPTION\n" << roff(app.get_description()) << "\n"
    << ".SH OPTIONS\n";
  man_options(m, app);
  if (!commands_of(app).empty()) {
    m << ".SH COMMANDS\n";
    man_commands(m, app, info.program);
  }
  if (!app.get_footer().empty()) {
    m << ".SH \"EXIT STATUS AND ENVIRONMENT\"\n";
    man_footer(m, app.get_footer());
  }
  if (!info.see_also.empty()) {
    m << ".SH \"SEE ALSO\"\n";
    for (std::size_t i = 0; i < info.see_also.size(); ++i)
      m << ".BR " << roff(info.see_also[i]) << " (1)" << (i + 1 < info.see_also.size() ? "," : "") << "\n";
  }
  return m.str();
}

std::string bash_completion(const CLI::App& app, const std::string& program) {
  const std::string fn = "_" + shell_name(program);
  std::ostringstream b;
  b << "# bash completion for " << program << ", generated from its command line (tools/cli_docs).\n"
    << fn << "_spec() {\n  case \"$1\" in\n";
  completion_arms(b, app, "");
  b << "    *) subs=\"\"; opts=\"\"; vopts=\" \" ;;\n  esac\n}\n\n"
    << fn << "() {\n"
    << "  local cur=\"${COMP_WORDS[COMP_CWORD]}\" path=\"\" subs opts vopts w i skip=0\n"
    << "  " << fn << "_spec \"\"\n"
    << "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
    << "    w=\"${COMP_WORDS[i]}\"\n"
    << "    if ((skip)); then skip=0; continue; fi\n"
    << "    if [[ $w == -* ]]; then\n"
    << "      [[ $w != *=* && \"$vopts\" == *\" $w \"* ]] && skip=1\n"
    << "    elif [[ \" $subs \" == *\" $w \"* ]]; then\n"
    << "      path=\"$path $w\"\n"
    << "      " << fn << "_spec \"$path\"\n"
    << "    fi\n"
    << "  done\n"
    << "  if ((skip)); then\n"
    << "    COMPREPLY=($(compgen -f -- \"$cur\"))\n"
    << "  elif [[ $cur == -* || -z $subs ]]; then\n"
    << "    COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n"
    << "  else\n"
    << "    COMPREPLY=($(compgen -W \"$subs\" -- \"$cur\"))\n"
    << "  fi\n"
    << "}\n"
    << "complete -F " << fn << " " << program << "\n";
  return b.str();
}

void add_doc_options(CLI::App& app, ManInfo info) {
  const CLI::App* self = &app;
  app.add_option_function<std::string>(
         "--generate-man",
         [self, info](const std::string& path) {
           write_file(path, man_page(*self, info));
           throw CLI::Success();
         },
         "write the man page to FILE (build step)")
      ->group("");
  app.add_option_function<std::string>(
         "--generate-completion",
         [self, info](const std::string& path) {
           write_file(path, bash_completion(*self, info.program));
           throw CLI::Success();
         },
         "write the bash completion script to FILE (build step)")
      ->group("");
}

}  // namespace rig::cli_docs
