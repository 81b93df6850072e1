#include "graph/cli_help.h"

#include "graph/pipeline.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <sstream>

namespace soma::graph {

std::vector<CLI::App*> visibleCommands(const CLI::App& app) {
    return const_cast<CLI::App&>(app).get_subcommands([](CLI::App* sub) { return !sub->get_group().empty(); });
}

std::vector<std::string> longOptions(const CLI::App& command) {
    std::vector<std::string> options;
    for (const CLI::Option* o : command.get_options())
        for (const std::string& name : o->get_lnames())
            if (name != "help") options.push_back("--" + name);
    return options;
}

namespace {

// troff: a leading dot or quote would be read as a request, a backslash as an escape.
std::string roff(std::string text) {
    std::string out;
    for (char c : text) out += c == '\\' ? std::string("\\e") : c == '-' ? std::string("\\-") : std::string(1, c);
    if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
    return out;
}

// The `{a,b,c}` that CLI::IsMember adds to an option's type name, as a list.
std::vector<std::string> choicesOf(const CLI::Option& option) {
    std::string type = option.get_type_name();
    std::size_t open = type.find('{'), close = type.find('}', open);
    std::vector<std::string> choices;
    if (open == std::string::npos || close == std::string::npos) return choices;
    std::stringstream list(type.substr(open + 1, close - open - 1));
    for (std::string item; std::getline(list, item, ',');) choices.push_back(item.substr(item.find_first_not_of(' ')));
    return choices;
}

std::vector<std::string> startingWith(const std::vector<std::string>& names, const std::string& prefix) {
    std::vector<std::string> kept;
    for (const std::string& n : names)
        if (n.rfind(prefix, 0) == 0) kept.push_back(n);
    return kept;
}

// `--set` keys of the pipeline named on the command line: `name=`, `node.param=`, `node.type=`,
// and `node.param=value` for an enum once its key is typed.
std::vector<std::string> overrideKeys(const std::string& pipelineFile, const NodeRegistry& nodes,
                                      const std::string& prefix) {
    std::vector<std::string> keys;
    try {
        Pipeline pipeline = loadPipeline(pipelineFile, nodes);
        for (const auto& [name, value] : pipeline.params) keys.push_back(name + "=");
        for (const NodeInstance& node : pipeline.nodes) {
            keys.push_back(node.id + ".type=");
            for (const ParamDecl& p : node.type->params) {
                keys.push_back(node.id + "." + p.name + "=");
                for (const std::string& choice : p.choices) keys.push_back(node.id + "." + p.name + "=" + choice);
            }
        }
    } catch (const std::exception&) {
        return {}; // an unreadable or invalid pipeline completes nothing; `soma run` will say why
    }
    // Enum values only once their key is complete, so that a key is offered once.
    std::vector<std::string> kept;
    bool valueWanted = prefix.find('=') != std::string::npos;
    for (const std::string& k : startingWith(keys, prefix))
        if (valueWanted != (k.back() == '=')) kept.push_back(k);
    return kept;
}

} // namespace

std::string manPage(const CLI::App& app, const NodeRegistry& nodes, const std::string& version) {
    std::ostringstream out;
    out << ".TH SOMA 1 \"\" \"soma " << roff(version) << "\" \"User Commands\"\n.SH NAME\nsoma \\- "
        << roff(app.get_description()) << "\n.SH SYNOPSIS\n.B soma\n.I command\n[\\fIoptions\\fR]\n.SH COMMANDS\n";
    for (CLI::App* sub : visibleCommands(app)) {
        out << ".SS " << roff(sub->get_name()) << "\n" << roff(sub->get_description()) << "\n";
        for (const CLI::Option* o : sub->get_options()) {
            if (o->get_name() == "--help" || o->get_name().empty()) continue;
            out << ".TP\n.B " << roff(o->get_positional() ? o->get_name() : o->get_name(false, true)) << "\n"
                << roff(o->get_description()) << (o->get_required() ? " (required)" : "") << "\n";
        }
        if (sub->get_options().size() <= 1 && sub->get_help_ptr() == nullptr)
            out << ".PP\nIts own options: \\fBsoma " << roff(sub->get_name()) << " \\-\\-help\\fR.\n";
    }
    out << ".SH NODE TYPES\nThe types a pipeline's nodes can have (\\fBsoma nodes TYPE\\fR prints one).\n";
    for (const NodeType* t : nodes.all()) {
        out << ".SS " << roff(t->name) << " (version " << t->version << ")\n" << roff(t->doc) << "\n";
        for (const PortDecl& p : t->inputs)
            out << ".TP\n.B in " << roff(p.name) << "\n"
                << roff(p.type + (p.optional ? " (optional): " : ": ") + p.doc) << "\n";
        for (const PortDecl& p : t->outputs)
            out << ".TP\n.B out " << roff(p.name) << "\n" << roff(p.type + ": " + p.doc) << "\n";
        for (const ParamDecl& p : t->params)
            out << ".TP\n.B " << roff(p.name) << " = "
                << roff(p.defaultValue ? displayText(*p.defaultValue) : "(required)")
                << (p.unit.empty() ? "" : " " + roff(p.unit)) << "\n"
                << roff(p.doc) << "\n";
    }
    out << ".SH ENVIRONMENT\n.TP\n.B SOMA_CACHE\nthe cache folder when \\-\\-cache is not given (default "
           ".soma\\-cache)\n"
        << ".TP\n.B SOMA_CACHE_SALT\nTYPE=TEXT,... gives the nodes of TYPE (a bare TEXT: every node) new cache keys, "
           "for experiments "
           "on a node's code without spending its version\n"
        << ".SH SEE ALSO\nThe README and docs/ of the source tree; docs/nodes.md is the node reference.\n";
    return out.str();
}

std::vector<std::string> completions(CLI::App& app, const NodeRegistry& nodes, const std::vector<std::string>& words) {
    const std::string current = words.empty() ? "" : words.back();
    std::vector<std::string> commandNames;
    for (CLI::App* sub : visibleCommands(app)) commandNames.push_back(sub->get_name());
    if (words.size() <= 1) return startingWith(commandNames, current);
    CLI::App* command = nullptr;
    for (CLI::App* sub : visibleCommands(app))
        if (sub->get_name() == words[0]) command = sub;
    if (!command) return {};
    std::vector<std::string> typeNames;
    for (const NodeType* t : nodes.all()) typeNames.push_back(t->name);
    const std::string& previous = words[words.size() - 2];
    if (previous == "--set") {
        // The pipeline is the command's first word that is neither an option nor an option's value.
        for (std::size_t i = 1; i + 1 < words.size(); ++i) {
            if (words[i].rfind("-", 0) == 0) {
                const CLI::Option* o = command->get_option_no_throw(words[i]);
                i += o && o->get_type_size() != 0 && words[i].find('=') == std::string::npos; // skip its value
                continue;
            }
            return overrideKeys(words[i], nodes, current);
        }
        return {};
    }
    if (const CLI::Option* o = previous.rfind("-", 0) == 0 ? command->get_option_no_throw(previous) : nullptr) {
        std::vector<std::string> choices = choicesOf(*o);
        if (!choices.empty()) return startingWith(choices, current);
        return {}; // a value: files, numbers
    }
    if (current.rfind("-", 0) == 0) return startingWith(longOptions(*command), current);
    if (words[0] == "nodes") return startingWith(typeNames, current);
    if (words[0] == "help") {
        commandNames.insert(commandNames.end(), typeNames.begin(), typeNames.end());
        return startingWith(commandNames, current);
    }
    for (const CLI::Option* o : command->get_options())
        if (o->get_positional())
            if (std::vector<std::string> choices = choicesOf(*o); !choices.empty())
                return startingWith(choices, current);
    return {};
}

std::string bashCompletionScript() {
    return R"BASH(# bash completion for soma: `source <(soma completion bash)`, or save it as
# /etc/bash_completion.d/soma. Candidates come from `soma complete`, which reads the pipeline
# on the command line, so node ids and parameters complete after --set.
_soma() {
    local line=${COMP_LINE:0:COMP_POINT}
    local -a words candidates
    read -ra words <<< "$line"
    [[ $line == *[[:space:]] ]] && words+=("")
    local cur=${words[${#words[@]}-1]} c
    local IFS=$'\n'
    candidates=($("${words[0]}" complete -- "${words[@]:1}" 2>/dev/null))
    COMPREPLY=()
    for c in "${candidates[@]}"; do [[ $c == "$cur"* ]] && COMPREPLY+=("$c"); done
    # bash replaces only what follows the word's last '=' or ':' (COMP_WORDBREAKS).
    local typed=${cur%"${cur##*[=:]}"}
    [[ -n $typed ]] && COMPREPLY=("${COMPREPLY[@]#"$typed"}")
    # A key that ends in '=' wants its value next, not a space.
    [[ ${#COMPREPLY[@]} -eq 1 && ${COMPREPLY[0]} == *= ]] && compopt -o nospace 2>/dev/null
    return 0
}
complete -o default -F _soma soma
)BASH";
}

} // namespace soma::graph
