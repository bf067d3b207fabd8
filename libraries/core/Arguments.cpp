// SPDX-License-Identifier: GPL-3.0-or-later
// Arguments: OpenFOAM-style command lines (-case DIR, -help, -printDict NAME) on Boost.Program_options.
#include "core/Arguments.hpp"

#include "core/Log.hpp"

#include <boost/program_options.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <iostream>

namespace conflux {

namespace po = boost::program_options;

namespace {

const SourceLocation commandLine{"command line", 0};


// Boost names options "--case"; we write them as the user does, "-case".
std::string dashed(std::string name) {
    while (name.starts_with('-'))
        name.erase(0, 1);
    return "-" + name;
}

} // namespace

Arguments::Arguments(std::string application, std::string synopsis)
    : application_(std::move(application)), synopsis_(std::move(synopsis)) {}

Arguments& Arguments::option(const std::string& name, const std::string& valueName, const std::string& doc) {
    options_.push_back({name, valueName, doc, false});
    return *this;
}

Arguments& Arguments::flag(const std::string& name, const std::string& doc) {
    options_.push_back({name, "", doc, true});
    return *this;
}

Arguments& Arguments::printable(const Keys& keys) {
    ownedKeys_.push_back(std::make_shared<const Keys>(keys));
    keys_.push_back(ownedKeys_.back().get());
    return *this;
}

Arguments& Arguments::printable(const TypeTable& table) {
    tables_.push_back(&table);
    return *this;
}

std::string Arguments::help() const {
    std::vector<Option> all = {{"case", "DIR", "the case directory (default: .)", false}};
    all.insert(all.end(), options_.begin(), options_.end());
    std::vector<std::string> printables;
    for (const Keys* k : keys_)
        printables.push_back(k->name());
    for (const TypeTable* t : tables_)
        if (std::find(printables.begin(), printables.end(), t->family()) == printables.end())
            printables.push_back(t->family());
    std::string printDoc = "print the annotated default dictionary NAME and exit";
    if (!printables.empty()) printDoc += " (NAME: " + joinWords(printables) + ", or a type name)";
    all.push_back({"printDict", "NAME", printDoc, false});
    all.push_back({"help", "", "print this help and exit", true});
    all.push_back({"version", "", "print the version and exit", true});

    std::size_t width = 0;
    for (const Option& o : all)
        width = std::max(width, o.name.size() + (o.isFlag ? 0 : o.valueName.size() + 1));
    std::string out = "Usage: " + application_ + " [OPTIONS]\n\n" + synopsis_ + "\n\nOptions:\n";
    for (const Option& o : all) {
        const std::string left = "-" + o.name + (o.isFlag ? "" : " " + o.valueName);
        out += "  " + left + std::string(width + 1 - left.size() + 3, ' ') + o.doc + "\n";
    }
    return out;
}

bool Arguments::parse(int argc, const char* const* argv) {
    po::options_description desc;
    desc.add_options()("case", po::value<std::string>(), "")("printDict", po::value<std::string>(),
                                                             "")("help", "")("version", "");
    for (const Option& o : options_) {
        if (o.isFlag) {
            desc.add_options()(o.name.c_str(), o.doc.c_str());
        } else {
            desc.add_options()(o.name.c_str(), po::value<std::string>(), o.doc.c_str());
        }
    }

    std::vector<std::string> known = {"-case", "-printDict", "-help", "-version"};
    for (const Option& o : options_)
        known.push_back("-" + o.name);
    const std::string seeHelp = "(run '" + application_ + " -help' for the options)";

    // Long options only, also behind one dash (-case); no abbreviations, no short-option clusters.
    const int style = po::command_line_style::allow_long | po::command_line_style::long_allow_adjacent |
                      po::command_line_style::long_allow_next | po::command_line_style::allow_long_disguise;
    po::variables_map vm;
    try {
        const po::parsed_options parsed =
            po::command_line_parser(argc, argv).options(desc).style(style).allow_unregistered().run();
        for (const std::string& token : po::collect_unrecognized(parsed.options, po::include_positional)) {
            if (!token.starts_with('-'))
                throw InputError(commandLine, token, "an option " + seeHelp, "the stray argument '" + token + "'");
            const std::string name = dashed(token.substr(0, token.find('=')));
            const std::string suggestion = nearest(name, known);
            throw InputError(commandLine, name, "an option of " + application_ + " " + seeHelp,
                             "unknown option '" + name + "'" +
                                 (suggestion.empty() ? "" : "; did you mean '" + suggestion + "'?"));
        }
        po::store(parsed, vm);
    } catch (const po::invalid_command_line_syntax& e) {
        const std::string name = dashed(e.get_option_name());
        throw InputError(commandLine, name, "a value after " + name + " " + seeHelp, "nothing");
    } catch (const po::error_with_option_name& e) {
        throw InputError(commandLine, dashed(e.get_option_name()), "a valid use of the option " + seeHelp, e.what());
    } catch (const po::error& e) {
        throw InputError::syntax(commandLine, std::string(e.what()) + " " + seeHelp);
    }

    values_.clear();
    case_ = ".";
    for (const auto& [name, value] : vm) {
        const auto* text = boost::any_cast<std::string>(&value.value());
        values_[name] = text ? *text : "";
    }
    if (vm.count("case")) case_ = values_["case"];

    if (vm.count("help")) {
        std::cout << help() << std::flush;
        return false;
    }
    if (vm.count("version")) {
        std::cout << application_ << " (Conflux " << CONFLUX_VERSION << ")\n" << std::flush;
        return false;
    }
    if (vm.count("printDict")) {
        // Every match is printed: a family may exist in 2D and in 3D under one name ("shape").
        const std::string name = values_["printDict"];
        std::vector<std::string> names, matches;
        for (const Keys* k : keys_) {
            if (k->name() == name) matches.push_back(k->annotated());
            names.push_back(k->name());
        }
        for (const TypeTable* t : tables_) {
            if (t->family() == name) matches.push_back(t->annotated());
            names.push_back(t->family());
        }
        // A single type, by its name ("box") or qualified by its family ("shape::box").
        for (const TypeTable* t : tables_) {
            for (const std::string& type : t->typeNames()) {
                names.push_back(t->family() + "::" + type);
                if (name != type && name != t->family() + "::" + type) continue;
                std::string text = t->keysOf(type, commandLine).annotated();
                text.insert(text.find('\n') + 1, "type            " + type + ";\n");
                // A type with the same keys in 2D and 3D (stl) is printed once.
                if (std::find(matches.begin(), matches.end(), text) == matches.end()) matches.push_back(text);
            }
        }
        if (!matches.empty()) {
            for (std::size_t i = 0; i < matches.size(); ++i) std::cout << (i ? "\n" : "") << matches[i];
            std::cout << std::flush;
            return false;
        }
        std::sort(names.begin(), names.end());
        names.erase(std::unique(names.begin(), names.end()), names.end());
        const std::string suggestion = nearest(name, names);
        throw InputError(commandLine, "-printDict", "a printable name, one of: " + joinWords(names),
                         "'" + name + "'" + (suggestion.empty() ? "" : "; did you mean '" + suggestion + "'?"));
    }
    return true;
}

std::filesystem::path Arguments::casePath() const {
    return case_;
}

bool Arguments::has(const std::string& name) const {
    return values_.count(name) != 0;
}

std::string Arguments::value(const std::string& name) const {
    auto it = values_.find(name);
    if (it != values_.end()) return it->second;
    std::string usage = "-" + name;
    for (const Option& o : options_)
        if (o.name == name && !o.isFlag) usage += " " + o.valueName;
    throw InputError(commandLine, "-" + name, "the option " + usage + " (not given)");
}

double Arguments::scalar(const std::string& name) const {
    const std::string text = value(name);
    const std::string digits = text.starts_with('+') ? text.substr(1) : text;
    double x = 0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || !std::isfinite(x))
        throw InputError(commandLine, "-" + name, "a number", "'" + text + "'");
    return x;
}

long Arguments::integer(const std::string& name) const {
    const std::string text = value(name);
    const std::string digits = text.starts_with('+') ? text.substr(1) : text;
    long x = 0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size())
        throw InputError(commandLine, "-" + name, "an integer", "'" + text + "'");
    return x;
}

int runMain(Arguments& args, int argc, const char* const* argv, const std::function<int(const Arguments&)>& body) {
    // A file-size limit (ulimit -f) would kill the process by SIGXFSZ with no word; ignored, the write that
    // passes the limit fails with EFBIG instead, and the writer stops with that cause (core/AtomicFile).
    std::signal(SIGXFSZ, SIG_IGN);
    try {
        if (!args.parse(argc, argv)) return 0;
        return body(args);
    } catch (const std::exception& e) { // InputError, RuntimeError and everything else: one line
        Log::fatal(e.what());
    } catch (...) {
        Log::fatal("unknown exception");
    }
    return 1;
}

} // namespace conflux
