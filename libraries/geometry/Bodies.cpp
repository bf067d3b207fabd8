// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/Bodies.hpp"

#include <algorithm>
#include <map>

namespace conflux {

template <int D> std::vector<RigidState<D>> Bodies<D>::states(double t) const {
    std::vector<RigidState<D>> out(bodies_.size());
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
        const RigidState<D> own = bodies_[b].motion->state(t);
        out[b] = bodies_[b].parent < 0 ? own : compose(out[static_cast<std::size_t>(bodies_[b].parent)], own);
    }
    return out;
}

template <int D> const Keys& bodyKeys() {
    static const Keys keys = [] {
        Keys k("body", "One moving body: its motion, the body it rides on and the walls it moves");
        k.selected("motion", "the prescribed rigid motion { type ...; } (-printDict motion)", motionSelector<D>())
            .required();
        k.word("parent", "the body this one rides on (its motion carries this one's along)").optional();
        k.wordList("walls", "the walls of system/pointCloudDict that move with the body (default: the wall named "
                            "as the body)")
            .optional();
        return k;
    }();
    return keys;
}

template <int D> const Keys& geometryKeys() {
    static const Keys keys = [] {
        Keys k("geometry", "Moving bodies (constant/geometry); walls in no body are static");
        k.anyDict("bodies", "one entry per body: NAME { motion { type ...; } parent NAME; walls (NAMES); }")
            .defaultValue("{}");
        return k;
    }();
    return keys;
}

template <int D> Bodies<D> readBodies(const Dictionary& written, const std::vector<std::string>& wallNames) {
    const CheckContext context{D};
    const Dictionary geometry = geometryKeys<D>().check(written, context);
    const Dictionary& bodies = geometry.subDict("bodies");
    const std::vector<std::string> names = bodies.keys();

    struct Read {
        typename Bodies<D>::Body body;
        std::string parent;
    };
    std::vector<Read> read;
    std::map<std::string, std::size_t> index;
    std::vector<int> wallBody(wallNames.size(), -1);
    const std::string wallList = wallNames.empty() ? std::string("none") : joinWords(wallNames);
    for (const std::string& name : names) {
        if (!bodies.isDict(name))
            throw InputError(bodies.whereOf(name), name, "a body { motion { type ...; } }", "a value");
        const Dictionary d = bodyKeys<D>().check(bodies.subDict(name), context);
        Read r;
        r.body.name = name;
        r.body.where = bodies.whereOf(name);
        r.body.motion = motionSelector<D>().create(d.subDict("motion"), context);
        if (d.has("parent")) r.parent = d.get<std::string>("parent");
        std::vector<std::string> walls;
        if (d.has("walls"))
            walls = d.get<std::vector<std::string>>("walls");
        else if (std::find(wallNames.begin(), wallNames.end(), name) != wallNames.end())
            walls = {name};
        for (const std::string& w : walls) {
            const auto at = std::find(wallNames.begin(), wallNames.end(), w);
            if (at == wallNames.end())
                throw InputError(d.whereOf("walls"), "walls", "walls of system/pointCloudDict (" + wallList + ")",
                                 "'" + w + "'");
            const std::size_t wall = static_cast<std::size_t>(at - wallNames.begin());
            if (wallBody[wall] >= 0)
                throw InputError(
                    d.has("walls") ? d.whereOf("walls") : r.body.where, name, "each wall on one body at most",
                    "wall '" + w + "' on body '" + read[static_cast<std::size_t>(wallBody[wall])].body.name +
                        "' and on '" + name + "'");
            wallBody[wall] = static_cast<int>(read.size());
            r.body.walls.push_back(wall);
        }
        index[name] = read.size();
        read.push_back(std::move(r));
    }

    // Parents: known names, no cycles; then every body that moves no wall must carry a child.
    std::vector<int> parent(read.size(), -1);
    std::vector<char> hasChild(read.size(), 0);
    for (std::size_t b = 0; b < read.size(); ++b) {
        if (read[b].parent.empty()) continue;
        const Dictionary& d = bodies.subDict(read[b].body.name);
        const auto p = index.find(read[b].parent);
        if (p == index.end() || p->second == b) {
            std::vector<std::string> others;
            for (const std::string& n : names)
                if (n != read[b].body.name) others.push_back(n);
            throw InputError(d.whereOf("parent"), "parent",
                             "another body of constant/geometry (" +
                                 (others.empty() ? std::string("none") : joinWords(others)) + ")",
                             "'" + read[b].parent + "'");
        }
        parent[b] = static_cast<int>(p->second);
        hasChild[p->second] = 1;
    }
    for (std::size_t b = 0; b < read.size(); ++b) {
        std::vector<std::size_t> chain{b};
        for (int p = parent[b]; p >= 0; p = parent[static_cast<std::size_t>(p)]) {
            if (static_cast<std::size_t>(p) == b) {
                std::string cycle;
                for (std::size_t c : chain)
                    cycle += read[c].body.name + " -> ";
                throw InputError(bodies.subDict(read[b].body.name).whereOf("parent"), "parent",
                                 "parents that end at a body without a parent",
                                 "the cycle " + cycle + read[b].body.name);
            }
            if (chain.size() > read.size()) break; // a cycle not through b: found from one of its own bodies
            chain.push_back(static_cast<std::size_t>(p));
        }
    }
    for (std::size_t b = 0; b < read.size(); ++b)
        if (read[b].body.walls.empty() && !hasChild[b])
            throw InputError(read[b].body.where, read[b].body.name,
                             "a body that moves something: a wall of system/pointCloudDict named '" +
                                 read[b].body.name + "', a `walls` list (walls: " + wallList + ") or a child body",
                             "no wall and no child");

    // Parents before children: depth first from the roots, in the order written.
    std::vector<std::size_t> order;
    std::vector<char> placed(read.size(), 0);
    const auto place = [&](auto&& self, std::size_t b) -> void {
        if (placed[b]) return;
        if (parent[b] >= 0) self(self, static_cast<std::size_t>(parent[b]));
        placed[b] = 1;
        order.push_back(b);
    };
    for (std::size_t b = 0; b < read.size(); ++b)
        place(place, b);
    std::vector<int> position(read.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        position[order[k]] = static_cast<int>(k);

    Bodies<D> out;
    for (std::size_t b : order) {
        typename Bodies<D>::Body body = std::move(read[b].body);
        body.parent = parent[b] < 0 ? -1 : position[static_cast<std::size_t>(parent[b])];
        out.bodies_.push_back(std::move(body));
    }
    out.wallBody_.assign(wallNames.size(), -1);
    for (std::size_t w = 0; w < wallNames.size(); ++w)
        if (wallBody[w] >= 0) out.wallBody_[w] = position[static_cast<std::size_t>(wallBody[w])];
    return out;
}

template class Bodies<2>;
template class Bodies<3>;
template const Keys& geometryKeys<2>();
template const Keys& geometryKeys<3>();
template const Keys& bodyKeys<2>();
template const Keys& bodyKeys<3>();
template Bodies<2> readBodies<2>(const Dictionary&, const std::vector<std::string>&);
template Bodies<3> readBodies<3>(const Dictionary&, const std::vector<std::string>&);

} // namespace conflux
