// SPDX-License-Identifier: GPL-3.0-or-later
// Partitioner: Zoltan's RCB, RIB and HSFC behind one call.
#include "parallel/Partitioner.hpp"

#include "core/Error.hpp"

#include <mpi.h>
#include <zoltan.h>

#include <cstring>
#include <memory>

namespace conflux {

namespace {

const char* const methodWords[] = {"rcb", "rib", "hsfc"};

// What Zoltan's query functions read: this rank's points. Global ids are 64-bit, Zoltan's ZOLTAN_ID_TYPE
// (Debian's build) 32-bit: a global id is two entries, low word first.
template <int D> struct Points {
    const std::vector<Vec<D>>* x;
    const std::vector<std::int64_t>* ids;
    const std::vector<double>* weights;
};

template <int D> int numberOfPoints(void* data, int* ierr) {
    *ierr = ZOLTAN_OK;
    return static_cast<int>(static_cast<Points<D>*>(data)->x->size());
}

template <int D>
void listPoints(void* data, int numGid, int numLid, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids, int wdim, float* w,
                int* ierr) {
    const Points<D>& p = *static_cast<Points<D>*>(data);
    for (std::size_t i = 0; i < p.x->size(); ++i) {
        if (wdim == 1) w[i] = static_cast<float>((*p.weights)[i]);
        const auto id = static_cast<std::uint64_t>((*p.ids)[i]);
        gids[i * numGid] = static_cast<ZOLTAN_ID_TYPE>(id & 0xffffffffu);
        gids[i * numGid + 1] = static_cast<ZOLTAN_ID_TYPE>(id >> 32);
        lids[i * numLid] = static_cast<ZOLTAN_ID_TYPE>(i);
    }
    *ierr = ZOLTAN_OK;
}

template <int D> int dimensionOf(void*, int* ierr) {
    *ierr = ZOLTAN_OK;
    return D;
}

template <int D>
void coordinatesOf(void* data, int, int numLid, int count, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lids, int dim, double* out,
                   int* ierr) {
    const Points<D>& p = *static_cast<Points<D>*>(data);
    for (int k = 0; k < count; ++k) {
        const Vec<D>& x = (*p.x)[lids[k * numLid]];
        for (int d = 0; d < dim; ++d) out[k * dim + d] = x[d];
    }
    *ierr = ZOLTAN_OK;
}

void checkZoltan(int code, const char* call) {
    if (code != ZOLTAN_OK && code != ZOLTAN_WARN)
        throw RuntimeError(std::string("Zoltan: ") + call + " failed (code " + std::to_string(code) + ")");
}

} // namespace

const char* toString(PartitionMethod method) { return methodWords[static_cast<int>(method)]; }

const Keys& decomposeCloudDictKeys() {
    static const Keys keys = [] {
        Keys k("decomposeCloudDict", "How decomposeCloud splits the cloud into subdomains (system/decomposeCloudDict)");
        k.integer("numberOfSubdomains", "the number of subdomains (processor0 ... processorN-1), one per rank of the "
                                        "parallel run")
            .required()
            .min(1);
        k.word("method", "the geometric partitioner (Zoltan): rcb recursive coordinate bisection, rib recursive "
                         "inertial bisection, hsfc Hilbert space-filling curve")
            .required()
            .oneOf({"rcb", "rib", "hsfc"});
        k.scalar("imbalanceTolerance", "the largest subdomain's weight / the mean that the partitioner may leave")
            .defaultValue("1.01")
            .min(1);
        k.scalar("wallPointWeight", "a wall point's weight in the balance, a fluid point's being 1 (dry walls cost a "
                                    "time step little; 0 balances the fluid alone)")
            .defaultValue("1")
            .min(0);
        // 1.05: the 2D peer case on 2 ranks to t = 2 s took 255 s with it (43 new partitions, the slowest rank 1.02
        // times the mean at the end), 288 s with 1.2 (9, and 1.10), against 442 s on 1 rank (tests/benchmark/
        // parallelScaling, MAXIMBALANCE): a new partition costs a fresh AMG set-up and a migration, little beside.
        k.scalar("maxImbalance", "meshfreeFoam -parallel partitions the points anew (and moves them to their new ranks) "
                                 "when the largest rank's weight over the mean exceeds this, after a step's move")
            .defaultValue("1.05")
            .min(1, false);
        return k;
    }();
    return keys;
}

DecompositionSettings readDecompositionSettings(const std::filesystem::path& file) {
    if (!std::filesystem::exists(file))
        throw InputError(SourceLocation{file.string(), 0}, "numberOfSubdomains",
                         "a decomposeCloudDict (decomposeCloud -printDict decomposeCloudDict shows one)", "no such file");
    const Dictionary d = decomposeCloudDictKeys().check(Dictionary::readFile(file), {});
    DecompositionSettings s;
    s.subdomains = d.get<int>("numberOfSubdomains");
    const std::string method = d.get<std::string>("method");
    for (int m = 0; m < 3; ++m)
        if (method == methodWords[m]) s.method = static_cast<PartitionMethod>(m);
    s.imbalanceTolerance = d.get<double>("imbalanceTolerance");
    s.wallPointWeight = d.get<double>("wallPointWeight");
    s.maxImbalance = d.get<double>("maxImbalance");
    return s;
}

struct ZoltanHandle {
    Zoltan_Struct* zz = nullptr;
    ~ZoltanHandle() {
        if (zz) Zoltan_Destroy(&zz);
    }
};

template <int D>
GeometricPartitioner<D>::GeometricPartitioner(const DecompositionSettings& settings, const Communicator& comm)
    : settings_(settings), comm_(comm), zoltan_(std::make_unique<ZoltanHandle>()) {
    static const bool initialised = [] {
        float version = 0;
        checkZoltan(Zoltan_Initialize(0, nullptr, &version), "Zoltan_Initialize");
        return true;
    }();
    (void)initialised;
    zoltan_->zz = Zoltan_Create(MPI_Comm_f2c(comm.fortranHandle()));
    if (!zoltan_->zz) throw RuntimeError("Zoltan: Zoltan_Create failed");
    const char* methods[] = {"RCB", "RIB", "HSFC"};
    const std::string parts = std::to_string(settings.subdomains);
    const std::string tolerance = std::to_string(settings.imbalanceTolerance);
    // KEEP_CUTS: partOf() asks the kept cuts where a position lies (Zoltan_LB_Point_PP_Assign).
    const std::pair<const char*, const char*> params[] = {
        {"DEBUG_LEVEL", "0"},           {"LB_METHOD", methods[static_cast<int>(settings.method)]},
        {"NUM_GID_ENTRIES", "2"},       {"NUM_LID_ENTRIES", "1"},
        {"RETURN_LISTS", "PARTS"},      {"NUM_GLOBAL_PARTS", parts.c_str()},
        {"IMBALANCE_TOL", tolerance.c_str()}, {"KEEP_CUTS", "1"}};
    for (const auto& [name, value] : params) checkZoltan(Zoltan_Set_Param(zoltan_->zz, name, value), name);
}

template <int D> GeometricPartitioner<D>::~GeometricPartitioner() = default;
template <int D> GeometricPartitioner<D>::GeometricPartitioner(GeometricPartitioner&&) noexcept = default;
template <int D>
GeometricPartitioner<D>& GeometricPartitioner<D>::operator=(GeometricPartitioner&&) noexcept = default;

template <int D>
std::vector<int> GeometricPartitioner<D>::partition(const std::vector<Vec<D>>& x, const std::vector<std::int64_t>& ids,
                                                    const std::vector<double>& weights) {
    if (ids.size() != x.size() || (!weights.empty() && weights.size() != x.size()))
        throw RuntimeError("partitionPoints: positions, ids and weights differ in size");
    std::vector<int> part(x.size(), 0);
    const std::int64_t total = comm_.sum(static_cast<std::int64_t>(x.size()));
    if (total == 0) return part; // no point anywhere: no cuts either (partOf says 0)
    const int weighted = comm_.max(weights.empty() ? 0 : 1);
    const std::vector<double> unit(weighted && weights.empty() ? x.size() : 0, 1.0);
    Zoltan_Struct* zz = zoltan_->zz;
    checkZoltan(Zoltan_Set_Param(zz, "OBJ_WEIGHT_DIM", weighted ? "1" : "0"), "OBJ_WEIGHT_DIM");

    Points<D> points{&x, &ids, weights.empty() ? &unit : &weights};
    checkZoltan(Zoltan_Set_Num_Obj_Fn(zz, numberOfPoints<D>, &points), "Zoltan_Set_Num_Obj_Fn");
    checkZoltan(Zoltan_Set_Obj_List_Fn(zz, listPoints<D>, &points), "Zoltan_Set_Obj_List_Fn");
    checkZoltan(Zoltan_Set_Num_Geom_Fn(zz, dimensionOf<D>, &points), "Zoltan_Set_Num_Geom_Fn");
    checkZoltan(Zoltan_Set_Geom_Multi_Fn(zz, coordinatesOf<D>, &points), "Zoltan_Set_Geom_Multi_Fn");

    int changes = 0, numGid = 0, numLid = 0, numImport = 0, numExport = 0;
    ZOLTAN_ID_PTR importGids = nullptr, importLids = nullptr, exportGids = nullptr, exportLids = nullptr;
    int *importProcs = nullptr, *importParts = nullptr, *exportProcs = nullptr, *exportParts = nullptr;
    const int code = Zoltan_LB_Partition(zz, &changes, &numGid, &numLid, &numImport, &importGids, &importLids,
                                         &importProcs, &importParts, &numExport, &exportGids, &exportLids,
                                         &exportProcs, &exportParts);
    // RETURN_LISTS PARTS: the export lists name every local point with its part.
    if (code == ZOLTAN_OK || code == ZOLTAN_WARN)
        for (int k = 0; k < numExport; ++k) part[exportLids[k * numLid]] = exportParts[k];
    Zoltan_LB_Free_Part(&importGids, &importLids, &importProcs, &importParts);
    Zoltan_LB_Free_Part(&exportGids, &exportLids, &exportProcs, &exportParts);
    checkZoltan(code, "Zoltan_LB_Partition");
    if (numExport != static_cast<int>(x.size()))
        throw RuntimeError("Zoltan: Zoltan_LB_Partition assigned " + std::to_string(numExport) + " of " +
                           std::to_string(x.size()) + " points");
    // The query functions point at this call's arrays: none may be called after it returns.
    cut_ = true;
    return part;
}

template <int D> int GeometricPartitioner<D>::partOf(const Vec<D>& x) const {
    if (!cut_) return 0;
    double coords[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) coords[d] = x[d];
    int proc = 0, part = 0;
    checkZoltan(Zoltan_LB_Point_PP_Assign(zoltan_->zz, coords, &proc, &part), "Zoltan_LB_Point_PP_Assign");
    return part;
}

template <int D>
std::vector<int> partitionPoints(const std::vector<Vec<D>>& x, const std::vector<std::int64_t>& ids,
                                 const std::vector<double>& weights, const DecompositionSettings& settings,
                                 const Communicator& comm) {
    if (settings.subdomains == 1) {
        if (ids.size() != x.size() || (!weights.empty() && weights.size() != x.size()))
            throw RuntimeError("partitionPoints: positions, ids and weights differ in size");
        return std::vector<int>(x.size(), 0);
    }
    GeometricPartitioner<D> partitioner(settings, comm);
    return partitioner.partition(x, ids, weights);
}

template class GeometricPartitioner<2>;
template class GeometricPartitioner<3>;

template std::vector<int> partitionPoints<2>(const std::vector<Vec<2>>&, const std::vector<std::int64_t>&,
                                             const std::vector<double>&, const DecompositionSettings&,
                                             const Communicator&);
template std::vector<int> partitionPoints<3>(const std::vector<Vec<3>>&, const std::vector<std::int64_t>&,
                                             const std::vector<double>&, const DecompositionSettings&,
                                             const Communicator&);

} // namespace conflux
