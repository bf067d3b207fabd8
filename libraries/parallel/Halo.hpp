// SPDX-License-Identifier: GPL-3.0-or-later
// Halo: the other ranks' points near this rank's own, appended to its cloud, and the updates that keep
// their values those of their owners.
//
// Usage:
//     Cloud<D> cloud = readCloud<D>(processor / t / "cloud.vtp");      // this rank's own points
//     const Halo<D> halo = Halo<D>::append(cloud, width, world);      // + the halo: [halo.owned(), size())
//     complex.build(cloud, alpha);  ... V ...                          // the serial code, on owned + halo
//     halo.update(V);                                                  // halo entries = their owners' values
//     for (std::size_t i = 0; i < halo.owned(); ++i) total += V[i];    // sums over owned points only
//     const double volume = world.sum(total);
//
// Notes: the halo holds every point of another rank within `width` of one of this rank's points, with every
// column, and no other (found among those in the cells of side width / 2 within two cells of a cell with a point
// of this rank, inside `width` of this rank's bounding box, then each checked against the own points). A phase whose result at a point depends on the points within R of it gives each owned point
// its serial result when width >= R. update() is collective; append() too. The cloud's first owned() points
// must not be reordered while the halo is in use; points added by the caller go after the halo.
#pragma once

#include "cloud/Cloud.hpp"
#include "linearSolvers/Communicator.hpp"

#include <cstdint>
#include <vector>

namespace conflux {

template <int D> class Halo {
public:
    /// Append the halo of width `width` to `cloud`, whose points are all this rank's own (collective).
    static Halo append(Cloud<D>& cloud, double width, const Communicator& comm);

    /// The number of this rank's own points: the cloud's first owned() points.
    std::size_t owned() const { return owned_; }
    /// The number of halo points, after the owned ones.
    std::size_t size() const { return size_; }
    /// For each halo point, the rank that owns it.
    const std::vector<int>& owners() const { return owners_; }

    /// Set the halo entries of a per-point array (owned() + size() long at least) to their owners' (collective).
    void update(std::vector<double>& values) const;
    void update(std::vector<Vec<D>>& values) const;
    void update(std::vector<std::int32_t>& values) const;
    void update(std::vector<std::int64_t>& values) const;

    /// Add the halo entries of a per-point array to their owners' entries, then set them to 0 (collective): what
    /// this rank gave to points it does not own (a deleted point's mass handed to its neighbours) reaches them.
    void addToOwners(std::vector<double>& values) const;

    /// For each point of the cloud: 1 for an own point and for a halo point within `width` of one (and a few more:
    /// the cells of side width / 2 within two cells of an own point's), 0 for the rest of the halo (local, no
    /// communication). A phase that needs less than the halo's width can leave the rest out.
    std::vector<char> near(const Cloud<D>& cloud, double width) const;
    /// Remove the halo points from the cloud (the caller's points after them, if any, stay).
    void remove(Cloud<D>& cloud) const;

private:
    void keepNearest(const Cloud<D>& cloud, double width);
    template <typename T> void updateItems(std::vector<T>& values) const;
    Communicator comm_ = Communicator::world();
    std::size_t owned_ = 0, size_ = 0;
    std::vector<std::vector<std::size_t>> sendTo_; ///< per rank: the owned points it holds in its halo
    std::vector<int> owners_;
};

extern template class Halo<2>;
extern template class Halo<3>;

} // namespace conflux
