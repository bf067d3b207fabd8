// SPDX-License-Identifier: GPL-3.0-or-later
// Bodies: the moving bodies of a case (constant/geometry): each a name, a prescribed rigid motion, an
// optional parent body it rides on, and the walls of system/pointCloudDict that move with it.
//
// Usage (constant/geometry; -printDict geometry, -printDict motion):
//     bodies
//     {
//         piston { motion { type oscillatingLinearMotion; amplitude (0.02 0); omega 6.2832; } }  // wall 'piston'
//         car    { motion { type linearMotion; velocity (2 0 0); } walls (carBody); }
//         wheels { parent car; walls (frontWheel rearWheel);
//                  motion { type rotatingMotion; origin (1 0.3 0); axis (0 0 1); omega -20; } }
//     }
//
//     Bodies<2> bodies = readBodies<2>(Dictionary::readFile("constant/geometry"), wallNames);
//     int b = bodies.bodyOfWall(w);                      // -1: the wall does not move
//     std::vector<RigidState<2>> now = bodies.states(t); // per body, composed with its parents' motions
//
// Notes: a body moves the walls listed in `walls`, or, without that key, the wall with the body's own name;
// a body without walls must be the parent of another (a frame, such as a car whose wheels are the walls).
// A child's motion is given in the placement at t = 0 (its origin and axis where they are at t = 0) and is
// carried along by its parent's. Walls in no body are static. Every name is checked: an unknown parent or
// wall, a cycle of parents, a wall on two bodies or a body that moves nothing is an InputError with the
// file:line of its entry.
#pragma once

#include "geometry/RigidMotion.hpp"

#include <memory>
#include <string>
#include <vector>

namespace conflux {

template <int D> class Bodies {
public:
    struct Body {
        std::string name;
        std::shared_ptr<const RigidMotion<D>> motion;
        int parent = -1;                ///< index of the parent body, -1: none
        std::vector<std::size_t> walls; ///< indices of the walls it moves
        SourceLocation where;
    };

    std::size_t size() const { return bodies_.size(); }
    bool empty() const { return bodies_.empty(); }
    const Body& body(std::size_t b) const { return bodies_[b]; }
    /// The body that moves wall w, or -1 (static).
    int bodyOfWall(std::size_t w) const { return w < wallBody_.size() ? wallBody_[w] : -1; }
    /// The placement of every body at time t (parents applied), in body order.
    std::vector<RigidState<D>> states(double t) const;

private:
    template <int E> friend Bodies<E> readBodies(const Dictionary&, const std::vector<std::string>&);
    std::vector<Body> bodies_;  ///< parents before their children
    std::vector<int> wallBody_; ///< per wall
};

/// The declared keys of constant/geometry and of one body in D dimensions.
template <int D> const Keys& geometryKeys();
template <int D> const Keys& bodyKeys();

/// Read and check constant/geometry for a case whose walls (system/pointCloudDict, in order) are wallNames.
template <int D> Bodies<D> readBodies(const Dictionary& geometry, const std::vector<std::string>& wallNames);

extern template class Bodies<2>;
extern template class Bodies<3>;
extern template const Keys& geometryKeys<2>();
extern template const Keys& geometryKeys<3>();
extern template const Keys& bodyKeys<2>();
extern template const Keys& bodyKeys<3>();
extern template Bodies<2> readBodies<2>(const Dictionary&, const std::vector<std::string>&);
extern template Bodies<3> readBodies<3>(const Dictionary&, const std::vector<std::string>&);

} // namespace conflux
