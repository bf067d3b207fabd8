// SPDX-License-Identifier: GPL-3.0-or-later
// The `shape` selection tables: every shape type with its declared keys and its factory.
#include "geometry/Primitives.hpp"
#include "geometry/TriangulatedSurface.hpp"

#include <stdexcept>
#include <string>

namespace conflux {

namespace {

template <int D> using ShapeTable = Selector<Shape<D>>;

template <int D> Vec<D> vec(const Dictionary& d, const std::string& key) {
    return d.getVector(key, D);
}

/// The entry of key as written, for "got ..." in messages.
std::string written(const Dictionary& d, const std::string& key) {
    std::string text;
    for (const Token& t : d.entry(key).tokens) {
        if (!text.empty()) text += ' ';
        text += t.str();
    }
    return text;
}

/// Run a constructor; its std::invalid_argument (which says what was expected) becomes an
/// InputError at the entry of `key`.
template <class Make> auto construct(const Dictionary& d, const std::string& key, const std::string& got, Make make) {
    try {
        return make();
    } catch (const std::invalid_argument& e) {
        throw InputError(d.whereOf(key), key, e.what(), got);
    }
}

/// The doc line of a type registered under `type`, noting an alias of `canonical`.
std::string typeDoc(const std::string& doc, const std::string& type, const std::string& canonical) {
    return type == canonical ? doc : doc + " (the same as " + canonical + ")";
}

template <int D> Keys boxKeys(const std::string& type) {
    Keys k(type, typeDoc(D == 2 ? "an axis-aligned rectangle" : "an axis-aligned box", type, "box"));
    k.vector("min", "the lower corner [m]").required().dimensioned();
    k.vector("max", "the upper corner, greater than min in every component [m]").required().dimensioned();
    return k;
}

template <int D> Keys sphereKeys(const std::string& type) {
    Keys k(type, typeDoc(D == 2 ? "a circle" : "a sphere", type, "sphere"));
    k.vector("centre", "the centre [m]").required().dimensioned();
    k.scalar("radius", "the radius [m]").required().positive();
    return k;
}

template <int D> Keys halfSpaceKeys(const std::string& type) {
    const std::string doc = D == 2 ? "a half-plane" : "a half-space";
    Keys k(type, typeDoc(doc + ": inside where (x - point).normal < 0", type, "halfSpace"));
    k.vector("point", "a point on the boundary [m]").required().dimensioned();
    k.vector("normal", "the outward normal (normalised on input; not zero)").required().dimensioned();
    return k;
}

template <int D> void addPrimitives(ShapeTable<D>& table) {
    auto makeBox = [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<Shape<D>> {
        return construct(d, "max", written(d, "max") + " with min " + written(d, "min"),
                         [&] { return std::make_unique<Box<D>>(vec<D>(d, "min"), vec<D>(d, "max")); });
    };
    auto makeSphere = [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<Shape<D>> {
        return construct(d, "radius", written(d, "radius"),
                         [&] { return std::make_unique<Sphere<D>>(vec<D>(d, "centre"), d.get<double>("radius")); });
    };
    auto makeHalfSpace = [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<Shape<D>> {
        return construct(d, "normal", written(d, "normal"),
                         [&] { return std::make_unique<HalfSpace<D>>(vec<D>(d, "point"), vec<D>(d, "normal")); });
    };
    table.add("box", boxKeys<D>("box"), makeBox);
    table.add("sphere", sphereKeys<D>("sphere"), makeSphere);
    table.add("halfSpace", halfSpaceKeys<D>("halfSpace"), makeHalfSpace);

    if constexpr (D == 2) {
        // The names a 2D user reaches for; they exist only in the 2D table.
        table.add("rectangle", boxKeys<D>("rectangle"), makeBox);
        table.add("circle", sphereKeys<D>("circle"), makeSphere);
        table.add("halfPlane", halfSpaceKeys<D>("halfPlane"), makeHalfSpace);

        Keys polygon("polygon", "a simple polygon (either orientation)");
        polygon.vectorList("points", "the vertices in order, at least 3, no self-intersection [m]").required().size(2);
        table.add("polygon", polygon, [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<Shape<2>> {
            std::vector<Vec<2>> points;
            for (const Eigen::VectorXd& p : d.getVectorList("points", 2))
                points.emplace_back(p);
            return construct(d, "points", written(d, "points"),
                             [&] { return std::make_unique<Polygon>(std::move(points)); });
        });
    } else {
        Keys cylinder("cylinder", "a finite capped cylinder from point1 to point2 (any orientation)");
        cylinder.vector("point1", "the centre of one cap [m]").required().dimensioned();
        cylinder.vector("point2", "the centre of the other cap, different from point1 [m]").required().dimensioned();
        cylinder.scalar("radius", "the radius [m]").required().positive();
        table.add("cylinder", cylinder, [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<Shape<3>> {
            return construct(d, "point2", written(d, "point2") + " with point1 " + written(d, "point1"), [&] {
                return std::make_unique<Cylinder>(vec<3>(d, "point1"), vec<3>(d, "point2"), d.get<double>("radius"));
            });
        });
    }
}

template <int D, class Combination>
void addCombination(ShapeTable<D>& table, const std::string& type, const std::string& doc,
                    const std::string& shapesDoc) {
    Keys keys(type, doc);
    keys.selectedList("shapes", shapesDoc, table).required();
    // The table is a function-local static that outlives every factory call.
    table.add(type, keys, [&table](const Dictionary& d, const CheckContext& context) -> std::unique_ptr<Shape<D>> {
        std::vector<typename Csg<D>::Operand> operands;
        for (const Dictionary* sub : d.dictList("shapes"))
            operands.emplace_back(table.create(*sub, context));
        const std::string got = std::to_string(operands.size()) + (operands.size() == 1 ? " shape" : " shapes");
        return construct(d, "shapes", got, [&] { return std::make_unique<Combination>(std::move(operands)); });
    });
}

template <int D> void addShapes(ShapeTable<D>& table) {
    addPrimitives<D>(table);
    // A file's surface: itself in 3D, its section by a plane in 2D. Bad files are InputErrors of their own.
    table.add("stl", stlKeys(), [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<Shape<D>> {
        const SurfaceOptions options = surfaceOptions(d);
        if constexpr (D == 3)
            return std::make_unique<TriangulatedSurface>(options);
        else
            return std::make_unique<SurfaceSection>(options);
    });
    addCombination<D, Union<D>>(table, "union", "the union of shapes",
                                "the shapes to unite (at least 1), each { type ...; }");
    addCombination<D, Intersection<D>>(table, "intersection", "the intersection of shapes",
                                       "the shapes to intersect (at least 1), each { type ...; }");
    addCombination<D, Difference<D>>(
        table, "difference", "the first shape minus all others",
        "the shape to cut from, then the shapes cut out (at least 2 in all), each { type ...; }");
}

} // namespace

template <int D> const Selector<Shape<D>>& shapeSelector() {
    // Filled in a second step: combinations refer to the table itself (nested shapes), which a
    // lambda initialising the static could not do without recursive initialisation.
    static ShapeTable<D> table("shape", D == 2 ? "2D shapes: primitives and their combinations"
                                               : "3D shapes: primitives and their combinations");
    static const bool filled = (addShapes<D>(table), true);
    (void)filled;
    return table;
}

template <int D> std::unique_ptr<Shape<D>> makeShape(const Dictionary& dict) {
    return shapeSelector<D>().create(dict, CheckContext{.dimension = D});
}

template const Selector<Shape<2>>& shapeSelector<2>();
template const Selector<Shape<3>>& shapeSelector<3>();
template std::unique_ptr<Shape<2>> makeShape<2>(const Dictionary&);
template std::unique_ptr<Shape<3>> makeShape<3>(const Dictionary&);

} // namespace conflux
