// SPDX-License-Identifier: GPL-3.0-or-later
// TimeSelection: -time LIST and -latestTime over the time directories that hold a given file.
#include "core/TimeSelection.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

namespace conflux {

namespace {

const SourceLocation commandLine{"command line", 0};

std::string names(const std::vector<TimeDirectory>& times) {
    std::vector<std::string> words;
    for (const TimeDirectory& t : times)
        words.push_back(t.name);
    return joinWords(words);
}

std::optional<double> number(const std::string& text) {
    double x = 0;
    const std::string digits = text.starts_with('+') ? text.substr(1) : text;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || !std::isfinite(x))
        return std::nullopt;
    return x;
}

// Time names are printed with 8 significant digits, so a typed time and a directory agree to far better
// than 1e-9 relative; the absolute floor lets "0" match "0" and "1e-12" round-offs.
bool sameTime(double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max({std::abs(a), std::abs(b), 1e-3});
}

} // namespace

void addTimeOptions(Arguments& args) {
    args.option("time", "LIST",
                "the times to process: comma-separated times and ranges A:B, e.g. 0.5 or 0,0.5:1 (default: all)")
        .flag("latestTime", "process only the latest time");
}

TimeSelection selectTimes(const Case& theCase, const Arguments& args, const std::string& file) {
    TimeSelection s;
    for (const TimeDirectory& t : theCase.times())
        if (std::filesystem::is_regular_file(theCase.root() / t.name / file)) s.all.push_back(t);
    if (s.all.empty())
        throw InputError(commandLine, "-case",
                         "a case with at least one time directory holding " + file + " (run pointCloudGenerate first)",
                         "none in '" + theCase.root().string() + "'");
    const std::string valid = "a time of the case, one of: " + names(s.all);

    if (args.has("time") && args.has("latestTime"))
        throw InputError(commandLine, "-time", "either -time or -latestTime, not both", "both");
    if (args.has("latestTime")) {
        s.times = {s.all.back()};
        s.explicitly = true;
        return s;
    }
    if (!args.has("time")) {
        s.times = s.all;
        return s;
    }

    s.explicitly = true;
    const std::string list = args.value("time");
    std::vector<char> chosen(s.all.size(), 0);
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string item = list.substr(start, comma - start);
        start = comma + 1;
        const std::size_t colon = item.find(':');
        if (colon == std::string::npos) {
            const auto t = number(item);
            if (!t) throw InputError(commandLine, "-time", "a time or a range A:B (" + valid + ")", "'" + item + "'");
            const auto it = std::find_if(s.all.begin(), s.all.end(), [&](const TimeDirectory& d) {
                return d.name == item || sameTime(d.time, *t);
            });
            if (it == s.all.end())
                throw InputError(commandLine, "-time", valid,
                                 "'" + item + "' (no " + item + "/" + file + " in '" + theCase.root().string() + "')");
            chosen[static_cast<std::size_t>(it - s.all.begin())] = 1;
            continue;
        }
        const std::string lowText = item.substr(0, colon), highText = item.substr(colon + 1);
        const auto low =
            lowText.empty() ? std::optional<double>(-std::numeric_limits<double>::infinity()) : number(lowText);
        const auto high =
            highText.empty() ? std::optional<double>(std::numeric_limits<double>::infinity()) : number(highText);
        if (!low || !high || *high < *low)
            throw InputError(commandLine, "-time", "a range A:B of two times with A <= B", "'" + item + "'");
        bool any = false;
        for (std::size_t i = 0; i < s.all.size(); ++i) {
            const double t = s.all[i].time;
            if ((t >= *low || sameTime(t, *low)) && (t <= *high || sameTime(t, *high))) {
                chosen[i] = 1;
                any = true;
            }
        }
        if (!any) throw InputError(commandLine, "-time", "a range holding " + valid, "'" + item + "' (none in it)");
    }
    for (std::size_t i = 0; i < s.all.size(); ++i)
        if (chosen[i]) s.times.push_back(s.all[i]);
    return s;
}

} // namespace conflux
