// SPDX-License-Identifier: GPL-3.0-or-later
// Selector: run-time selection of a model by its `type` name (no macro families).
//
// Usage:
//     const Selector<Shape2>& shapes = shapeSelector2();      // a function-local static table
//     std::unique_ptr<Shape2> s = shapes.create(dict.subDict("fluid"), context);
//     // in the library that owns the family:
//     Selector<Shape2>& table() { static Selector<Shape2> t("shape", "analytic shapes"); return t; }
//     table.add("box", boxKeys(), [](const Dictionary& d, const CheckContext& c) { return ...; });
//
// Notes: create() reads `type`, rejects an unknown name listing the valid ones, checks the type's
// declared keys (filling defaults), then calls the factory with the checked dictionary.
#pragma once

#include "core/Keys.hpp"

#include <functional>
#include <map>
#include <memory>

namespace conflux {

template <class Base, class... Args>
class Selector : public TypeTable {
public:
    using Factory = std::function<std::unique_ptr<Base>(const Dictionary&, const CheckContext&, Args...)>;

    using TypeTable::TypeTable;

    void add(const std::string& type, Keys keys, Factory factory) {
        addType(type, std::move(keys));
        factories_[type] = std::move(factory);
    }

    std::unique_ptr<Base> create(const Dictionary& d, const CheckContext& context, Args... args) const {
        Dictionary checked = check(d, context);
        return factories_.at(checked.template get<std::string>("type"))(checked, context, args...);
    }

private:
    std::map<std::string, Factory> factories_;
};

} // namespace conflux
