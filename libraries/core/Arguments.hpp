// SPDX-License-Identifier: GPL-3.0-or-later
// Arguments: the common command line of every application (Boost.Program_options).
//
// Usage:
//     int main(int argc, char** argv) {
//         Arguments args("pointCloudGenerate", "Generate the initial point cloud from system/pointCloudDict");
//         args.printable(pointCloudDictKeys());                 // -printDict pointCloudDict
//         args.option("seed", "N", "random seed of the advancing front");
//         return runMain(args, argc, argv, [&](const Arguments& a) { ...; return 0; });
//     }
//
// Every application takes -case DIR (default .), -help, -version and -printDict NAME. Options are
// written OpenFOAM-style with one dash (-case), two dashes also work.
//
// Notes: runMain catches every exception, prints one message behind "--> FATAL ERROR:" (scripts
// grep for it) and returns 1; -help, -version and -printDict print and return 0.
#pragma once

#include "core/Keys.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace conflux {

class Arguments {
public:
    Arguments(std::string application, std::string synopsis);

    /// An option with a value: -name VALUE.
    Arguments& option(const std::string& name, const std::string& valueName, const std::string& doc);
    /// A switch: -name.
    Arguments& flag(const std::string& name, const std::string& doc);
    /// Make a dictionary's declared keys, or a type family and its types, available to -printDict.
    Arguments& printable(const Keys& keys);
    Arguments& printable(const TypeTable& table);

    /// Parse the command line. Returns false when -help, -version or -printDict was served
    /// (the caller exits 0). Throws InputError (file "command line") for unknown options,
    /// missing values or an unknown -printDict name.
    bool parse(int argc, const char* const* argv);

    const std::string& application() const { return application_; }
    std::filesystem::path casePath() const;
    bool has(const std::string& name) const;
    /// The value of an option; InputError when absent.
    std::string value(const std::string& name) const;
    /// The value read as a number; InputError naming the option when it is not one.
    double scalar(const std::string& name) const;
    long integer(const std::string& name) const;

    /// The help text (as -help prints it).
    std::string help() const;

private:
    struct Option { std::string name, valueName, doc; bool isFlag; };
    std::string application_, synopsis_;
    std::vector<Option> options_;
    std::vector<const Keys*> keys_;
    std::vector<std::shared_ptr<const Keys>> ownedKeys_; ///< printable(keys) keeps a copy (a temporary is safe)
    std::vector<const TypeTable*> tables_;
    std::map<std::string, std::string> values_;
    std::filesystem::path case_ = ".";
};

/// Run body(args) after parsing; any exception becomes one "--> FATAL ERROR: ..." line and exit code 1.
int runMain(Arguments& args, int argc, const char* const* argv, const std::function<int(const Arguments&)>& body);

} // namespace conflux
