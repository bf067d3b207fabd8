// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/RowMap.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

namespace conflux {

namespace {

[[noreturn]] void repeated(const char* which, RowKey key, std::size_t first, std::size_t second) {
    throw RuntimeError(std::string("RowMap: the ") + which + " rows " + std::to_string(first) + " and " +
                       std::to_string(second) + " have the same key " + std::to_string(key));
}

} // namespace

void RowMap::setReference(std::span<const RowKey> keys) {
    if (keys.size() > static_cast<std::size_t>(std::numeric_limits<LocalIndex>::max()))
        throw RuntimeError("RowMap: " + std::to_string(keys.size()) + " rows exceed the local index range");
    referenceKeys_.assign(keys.begin(), keys.end());
    sortedReference_.resize(keys.size());
    for (std::size_t j = 0; j < keys.size(); ++j)
        sortedReference_[j] = {keys[j], static_cast<LocalIndex>(j)};
    std::sort(sortedReference_.begin(), sortedReference_.end());
    for (std::size_t j = 1; j < sortedReference_.size(); ++j)
        if (sortedReference_[j].first == sortedReference_[j - 1].first)
            repeated("reference", sortedReference_[j].first, static_cast<std::size_t>(sortedReference_[j - 1].second),
                     static_cast<std::size_t>(sortedReference_[j].second));
    referenceRowOf_.clear();
    rows_ = referenceRows();
    newRows_ = vanishedRows_ = 0;
    identical_ = true;
}

void RowMap::match(std::span<const RowKey> keys) {
    rows_ = static_cast<LocalIndex>(keys.size());
    // The usual case between rebuilds on a cloud whose points did not change: nothing to look up.
    identical_ = keys.size() == referenceKeys_.size() &&
                 (keys.empty() || std::memcmp(keys.data(), referenceKeys_.data(), keys.size_bytes()) == 0);
    if (identical_) {
        referenceRowOf_.clear();
        newRows_ = vanishedRows_ = 0;
        return;
    }
    referenceRowOf_.resize(keys.size());
    referenceMatched_.assign(referenceKeys_.size(), 0);
    newRows_ = 0;
    LocalIndex matched = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const auto at =
            std::lower_bound(sortedReference_.begin(), sortedReference_.end(),
                             std::pair<RowKey, LocalIndex>{keys[i], std::numeric_limits<LocalIndex>::min()});
        if (at == sortedReference_.end() || at->first != keys[i]) {
            referenceRowOf_[i] = none;
            ++newRows_;
            continue;
        }
        const auto j = static_cast<std::size_t>(at->second);
        if (referenceMatched_[j]) { // a repeated current key: find the first row for the message (rare, fatal)
            const auto other =
                std::find(referenceRowOf_.begin(), referenceRowOf_.begin() + std::ptrdiff_t(i), at->second);
            repeated("current", keys[i], static_cast<std::size_t>(other - referenceRowOf_.begin()), i);
        }
        referenceMatched_[j] = 1;
        referenceRowOf_[i] = at->second;
        ++matched;
    }
    vanishedRows_ = referenceRows() - matched;
}

} // namespace conflux
