// SPDX-License-Identifier: GPL-3.0-or-later
// InitialFields: setFields for point clouds — default values and values in regions (shapes) for the fields
// of the initial cloud, constants or expressions of x, y (, z). What setCloudFields reads from
// system/setFieldsDict.
//
// Usage:
//     // system/setFieldsDict
//     defaultFieldValues { velocity (0 0); dye 0; }              // a new field needs its default here
//     regions
//     (
//         {
//             shape       { type box; min (0 0); max (0.1 0.2); }   // any shape of pointCloudDict
//             fieldValues { velocity ("2*(0.2 - y)" 0); dye 1; }     // components: numbers or "expressions"
//         }
//     );
//
//     InitialFields<2> f = readInitialFields<2>(dict, cloud);   // checks names and types against the cloud
//     std::vector<std::size_t> set = f.apply(cloud);            // points set per region
//
// Notes: values go to the fluid points (interior and free surface); wall points take their walls' velocity
// in the solver, so they keep what they have (new fields: 0). The defaults are applied first, then the
// regions in order (a later region wins where they overlap), as OpenFOAM's setFields. velocity is a vector
// and pressure a scalar; the fields the solver computes at the start (acceleration, dynamicPressure, volume,
// mass, density, divergence) and the cloud's core arrays (kind, normal, h, id, patch) cannot be set. Any
// other field is carried by the points through the run (a dye). InputError with file:line for an unknown
// field (not in the cloud, not velocity or pressure, and without a default), a scalar given for a vector or
// the other way round, a vector of the wrong size, an expression that does not parse, a region that holds
// no fluid point, and a value that is not finite at some point (the point is named).
#pragma once

#include "cloud/Cloud.hpp"
#include "core/Expression.hpp"
#include "core/Keys.hpp"

#include <memory>
#include <string>
#include <vector>

namespace conflux {

/// One `name value;` of fieldValues or defaultFieldValues.
struct FieldAssignment {
    std::string field;
    bool isVector = false;
    std::vector<Expression> components; ///< 1 for a scalar, D for a vector
    SourceLocation where;
};

template <int D>
struct FieldRegion {
    std::unique_ptr<Shape<D>> shape;
    std::vector<FieldAssignment> values;
    SourceLocation where;
};

template <int D>
struct InitialFields {
    std::vector<FieldAssignment> defaults;
    std::vector<FieldRegion<D>> regions;

    /// Set the defaults, then each region. Returns the number of fluid points each region set.
    std::vector<std::size_t> apply(Cloud<D>& cloud) const;
};

/// The declared keys of system/setFieldsDict (for check and -printDict).
template <int D>
const Keys& setFieldsDictKeys();

/// Read and check a setFieldsDict against the cloud it will be applied to.
template <int D>
InitialFields<D> readInitialFields(const Dictionary& dict, const Cloud<D>& cloud);

/// Fields that cannot be set: the solver computes them at the start, or they are the cloud's core arrays.
/// Empty for a field that can be set, otherwise why not.
std::string whyNotSettable(const std::string& field);

extern template struct InitialFields<2>;
extern template struct InitialFields<3>;

} // namespace conflux
