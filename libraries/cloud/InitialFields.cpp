// SPDX-License-Identifier: GPL-3.0-or-later
#include "cloud/InitialFields.hpp"

#include "core/Log.hpp"
#include "geometry/Shape.hpp"

#include <array>
#include <cmath>
#include <set>
#include <sstream>

namespace conflux {

namespace {

std::vector<std::string> variableNames(int dimension) {
    return dimension == 2 ? std::vector<std::string>{"x", "y"} : std::vector<std::string>{"x", "y", "z"};
}

// A number, or a formula (a quoted string, or a single word such as y).
Expression component(const Token& t, int dimension, const std::string& field) {
    if (t.kind == Token::Kind::number) return Expression::constant(t.number);
    if (t.kind == Token::Kind::string || t.kind == Token::Kind::word)
        return Expression::parse(t.text, variableNames(dimension), t.where, field);
    throw InputError(t.where, field, "a number or an expression in quotes (\"2*y\")", t.kindName() + " " + t.str());
}

template <int D>
FieldAssignment assignment(const Entry& e) {
    FieldAssignment a;
    a.field = e.key;
    a.where = e.where;
    if (e.tokens.size() != 1)
        throw InputError(e.where, e.key, "one value: a number, an \"expression\" or a vector (a b" + std::string(D == 3 ? " c" : "") + ")",
                         std::to_string(e.tokens.size()) + " tokens");
    const Token& t = e.tokens.front();
    if (t.kind == Token::Kind::dictionary)
        throw InputError(e.where, e.key, "a value (a number, an \"expression\" or a vector), not a sub-dictionary");
    if (t.kind == Token::Kind::list) {
        if (t.items.size() != D)
            throw InputError(t.where, e.key, "a vector of " + std::to_string(D) + " components (the cloud is " + std::to_string(D) + "D)",
                             t.str());
        a.isVector = true;
        for (const Token& item : t.items) a.components.push_back(component(item, D, e.key));
    } else {
        a.components.push_back(component(t, D, e.key));
    }
    return a;
}

// What kind of field `name` is where it is set: a vector or a scalar, or unknown (-1).
template <int D>
int knownKind(const std::string& name, const Cloud<D>& cloud, const std::vector<FieldAssignment>& defaults) {
    if (name == "velocity" || cloud.hasVectorField(name)) return 1;
    if (name == "pressure" || cloud.hasScalarField(name)) return 0;
    for (const FieldAssignment& a : defaults)
        if (a.field == name) return a.isVector ? 1 : 0;
    return -1;
}

template <int D>
std::vector<FieldAssignment> assignments(const Dictionary& values, const Cloud<D>& cloud, const std::vector<FieldAssignment>* defaults) {
    std::vector<FieldAssignment> out;
    for (const std::string& key : values.keys()) {
        const Entry& e = values.entry(key);
        const std::string why = whyNotSettable(key);
        if (!why.empty()) throw InputError(e.where, key, "a field that can be set (velocity, pressure, or a field of your own)", why);
        FieldAssignment a = assignment<D>(e);
        const int kind = knownKind(key, cloud, defaults ? *defaults : out);
        if (kind < 0 && defaults) {
            std::string fields = "velocity, pressure";
            for (const auto& [name, f] : cloud.scalarFields())
                if (name != "pressure" && whyNotSettable(name).empty()) fields += ", " + name;
            for (const auto& [name, f] : cloud.vectorFields())
                if (name != "velocity" && whyNotSettable(name).empty()) fields += ", " + name;
            throw InputError(e.where, key, "a field of the cloud (" + fields + ") or one given a value in defaultFieldValues",
                             "'" + key + "'");
        }
        if (kind >= 0 && (kind == 1) != a.isVector)
            throw InputError(e.where, key,
                             kind == 1 ? "a vector (" + std::to_string(D) + " components): '" + key + "' is a vector field"
                                       : "a scalar: '" + key + "' is a scalar field",
                             e.tokens.front().str());
        out.push_back(std::move(a));
    }
    return out;
}

template <int D>
void assign(Cloud<D>& cloud, const FieldAssignment& a, const std::vector<std::size_t>& points) {
    std::array<double, D> x{};
    auto value = [&](std::size_t c, std::size_t i) {
        const double v = a.components[c](x);
        if (!std::isfinite(v)) {
            std::ostringstream os;
            os << v << " at the point (" << cloud.positions()[i].transpose() << ")";
            throw InputError(a.where, a.field, "an expression with a finite value at every point it sets", os.str());
        }
        return v;
    };
    if (a.isVector) {
        auto& f = cloud.vectorField(a.field);
        for (std::size_t i : points) {
            for (int d = 0; d < D; ++d) x[d] = cloud.positions()[i][d];
            for (int d = 0; d < D; ++d) f[i][d] = value(d, i);
        }
    } else {
        auto& f = cloud.scalarField(a.field);
        for (std::size_t i : points) {
            for (int d = 0; d < D; ++d) x[d] = cloud.positions()[i][d];
            f[i] = value(0, i);
        }
    }
}

} // namespace

std::string whyNotSettable(const std::string& field) {
    static const std::set<std::string> core{"kind", "normal", "h", "id", "patch"};
    static const std::set<std::string> computed{"acceleration", "dynamicPressure", "volume", "mass", "density", "divergence"};
    if (core.count(field)) return "'" + field + "' is a core array of the cloud (pointCloudGenerate makes it)";
    if (computed.count(field))
        return "'" + field + "' is computed by meshfreeFoam at the start from the cloud and the velocity";
    return "";
}

template <int D>
const Keys& setFieldsDictKeys() {
    static const Keys keys = [] {
        Keys region("region", "A region of the initial cloud and the values its fluid points take");
        region.selected("shape", "the region: any shape of pointCloudDict (box, sphere, cylinder, union, stl, ...)", shapeSelector<D>())
            .required();
        region.anyDict("fieldValues", "NAME VALUE; per field: a number, an \"expression\" of x y (z), or a vector of them")
            .required();
        Keys k("setFieldsDict", "Initial fields for setCloudFields: defaults, then regions in order (a later region wins)");
        k.anyDict("defaultFieldValues",
                  "NAME VALUE; for every fluid point first; a field the cloud does not have yet (a dye) needs its value here")
            .defaultValue("{}");
        k.dictList("regions", "the regions, each { shape { type ...; } fieldValues { ... } }", region).defaultValue("()");
        return k;
    }();
    return keys;
}

template <int D>
InitialFields<D> readInitialFields(const Dictionary& dict, const Cloud<D>& cloud) {
    const Dictionary d = setFieldsDictKeys<D>().check(dict, CheckContext{D});
    InitialFields<D> fields;
    fields.defaults = assignments<D>(d.subDict("defaultFieldValues"), cloud, nullptr);
    for (const Dictionary* r : d.dictList("regions")) {
        FieldRegion<D> region;
        region.shape = makeShape<D>(r->subDict("shape"));
        region.where = r->whereOf("shape");
        if (region.shape->open())
            throw InputError(region.where, "shape", "a closed region (an open surface has no inside)", region.shape->openReason());
        region.values = assignments<D>(r->subDict("fieldValues"), cloud, &fields.defaults);
        fields.regions.push_back(std::move(region));
    }
    if (fields.defaults.empty() && fields.regions.empty())
        throw InputError(dict.where(), "regions", "at least one region or default value (the dictionary sets nothing)");
    return fields;
}

template <int D>
std::vector<std::size_t> InitialFields<D>::apply(Cloud<D>& cloud) const {
    std::vector<std::size_t> fluid;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (cloud.kinds()[i] != PointKind::wall) fluid.push_back(i);
    for (const FieldAssignment& a : defaults) assign(cloud, a, fluid);
    std::vector<std::size_t> counts;
    for (const FieldRegion<D>& region : regions) {
        std::vector<std::size_t> inside;
        for (std::size_t i : fluid)
            if (region.shape->inside(cloud.positions()[i])) inside.push_back(i);
        if (inside.empty()) {
            std::ostringstream os;
            os << "none of the cloud's " << fluid.size() << " fluid points";
            throw InputError(region.where, "shape", "a region that holds fluid points", os.str());
        }
        for (const FieldAssignment& a : region.values) assign(cloud, a, inside);
        counts.push_back(inside.size());
    }
    return counts;
}

template struct InitialFields<2>;
template struct InitialFields<3>;
template const Keys& setFieldsDictKeys<2>();
template const Keys& setFieldsDictKeys<3>();
template InitialFields<2> readInitialFields<2>(const Dictionary&, const Cloud<2>&);
template InitialFields<3> readInitialFields<3>(const Dictionary&, const Cloud<3>&);

} // namespace conflux
