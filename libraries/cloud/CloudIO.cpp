// SPDX-License-Identifier: GPL-3.0-or-later
// CloudIO: cloud.vtp through VTK's XML PolyData writer and reader, and cloud.pvd.
//
// Columns reach VTK without copies where their layout is VTK's (SetArray over the column's memory)
// and come back through raw pointers: per-value virtual calls (SetValue, GetTuple), and on this
// scale every extra copy of the data, cost more than VTK's own work for a million points.
#include "cloud/CloudIO.hpp"
#include "cloud/CloudFileChecks.hpp"

#include "cloud/VtkMessages.hpp"

#include "core/AtomicFile.hpp"
#include "core/Case.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"

#include <vtkAOSDataArrayTemplate.h>
#include <vtkCellArray.h>
#include <vtkDataArraySelection.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <numeric>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace conflux {

namespace fs = std::filesystem;

namespace {

// The point-data arrays every cloud file has; any other point array is a named field.
constexpr std::array<const char*, 5> coreArrays = {"kind", "normal", "h", "id", "patch"};

bool isCoreArray(const std::string& name) {
    return std::any_of(coreArrays.begin(), coreArrays.end(), [&](const char* core) { return name == core; });
}

// ---------------------------------------------------------------------------------------------------
// Writing

// A VTK array over a column's own memory: nothing is copied. The writer only reads its input, and
// the cloud outlives the writer; save = 1 tells VTK the memory is not its to free.
template <class T>
vtkSmartPointer<vtkAOSDataArrayTemplate<T>> borrowedArray(const char* name, const T* values, std::size_t tuples,
                                                          int components) {
    auto array = vtkSmartPointer<vtkAOSDataArrayTemplate<T>>::New();
    array->SetName(name);
    array->SetNumberOfComponents(components);
    array->SetArray(const_cast<T*>(values), static_cast<vtkIdType>(tuples) * components, 1);
    return array;
}

template <class T>
vtkSmartPointer<vtkAOSDataArrayTemplate<T>> scalarArray(const char* name, const std::vector<T>& values) {
    return borrowedArray(name, values.data(), values.size(), 1);
}

// Vectors are stored with three components whatever D is, so ParaView treats them as vectors: a 3D
// column already is that array (Eigen's 3-vectors are three packed doubles), a 2D column gets z = 0.
template <int D> vtkSmartPointer<vtkDoubleArray> vectorArray(const char* name, const std::vector<Vec<D>>& values) {
    auto array = vtkSmartPointer<vtkDoubleArray>::New();
    array->SetName(name);
    array->SetNumberOfComponents(3);
    if constexpr (D == 3) {
        static_assert(sizeof(Vec<3>) == 3 * sizeof(double));
        const double* raw = values.empty() ? nullptr : values.front().data();
        array->SetArray(const_cast<double*>(raw), static_cast<vtkIdType>(values.size()) * 3, 1);
    } else {
        array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
        double* out = array->GetPointer(0);
        for (const Vec<D>& v : values) {
            for (int d = 0; d < 3; ++d)
                *out++ = d < D ? v[d] : 0.0;
        }
    }
    return array;
}

// Always checked, not asserted: a column of the wrong length would be written as a file that
// cannot be read back, and a reserved or doubled name as a file that reads back differently.
template <int D> void checkColumns(const Cloud<D>& cloud) {
    const std::size_t n = cloud.size();
    auto checkSize = [&](const std::string& name, std::size_t size) {
        if (size != n)
            throw std::invalid_argument("writeCloud: the column '" + name + "' has " + std::to_string(size) +
                                        " entries for " + std::to_string(n) + " points");
    };
    checkSize("kind", cloud.kinds().size());
    checkSize("normal", cloud.normals().size());
    checkSize("h", cloud.h().size());
    checkSize("id", cloud.ids().size());
    checkSize("patch", cloud.patch().size());
    for (const auto& [name, field] : cloud.scalarFields())
        checkSize(name, field.size());
    for (const auto& [name, field] : cloud.vectorFields())
        checkSize(name, field.size());

    auto check = [&](const std::string& name) {
        if (name.empty()) throw std::invalid_argument("writeCloud: a named field has an empty name");
        if (isCoreArray(name))
            throw std::invalid_argument("writeCloud: the field name '" + name + "' is reserved for a core array");
        if (cloud.hasScalarField(name) && cloud.hasVectorField(name))
            throw std::invalid_argument("writeCloud: '" + name + "' is both a scalar and a vector field");
    };
    for (const auto& [name, field] : cloud.scalarFields())
        check(name);
    for (const auto& [name, field] : cloud.vectorFields())
        check(name);
}

template <int D> vtkSmartPointer<vtkPolyData> toPolyData(const Cloud<D>& cloud, double time) {
    checkColumns(cloud);
    const vtkIdType n = static_cast<vtkIdType>(cloud.size());

    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetData(vectorArray<D>("Points", cloud.positions()));

    // One vertex cell per point, so every ParaView representation shows the points.
    auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
    connectivity->SetNumberOfTuples(n);
    std::iota(connectivity->GetPointer(0), connectivity->GetPointer(0) + n, vtkIdType(0));
    auto vertices = vtkSmartPointer<vtkCellArray>::New();
    vertices->SetData(1, connectivity);

    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetVerts(vertices);

    vtkPointData* pointData = poly->GetPointData();
    // PointKind is an enum, not an int32, so it is the one column copied rather than borrowed.
    auto kind = vtkSmartPointer<vtkTypeInt32Array>::New();
    kind->SetName("kind");
    kind->SetNumberOfTuples(n);
    std::transform(cloud.kinds().begin(), cloud.kinds().end(), kind->GetPointer(0),
                   [](PointKind k) { return static_cast<std::int32_t>(k); });
    pointData->AddArray(kind);
    pointData->AddArray(vectorArray<D>("normal", cloud.normals()));
    pointData->AddArray(scalarArray("h", cloud.h()));
    pointData->AddArray(scalarArray("id", cloud.ids()));
    pointData->AddArray(scalarArray("patch", cloud.patch()));
    for (const auto& [name, field] : cloud.scalarFields())
        pointData->AddArray(scalarArray(name.c_str(), field));
    for (const auto& [name, field] : cloud.vectorFields())
        pointData->AddArray(vectorArray<D>(name.c_str(), field));

    vtkFieldData* fieldData = poly->GetFieldData();
    auto dimension = vtkSmartPointer<vtkTypeInt32Array>::New();
    dimension->SetName("dimension");
    dimension->InsertNextValue(D);
    fieldData->AddArray(dimension);
    auto timeArray = vtkSmartPointer<vtkDoubleArray>::New();
    timeArray->SetName("time");
    timeArray->InsertNextValue(time);
    fieldData->AddArray(timeArray);
    auto patches = vtkSmartPointer<vtkStringArray>::New();
    patches->SetName("wallPatches");
    patches->SetNumberOfValues(static_cast<vtkIdType>(cloud.wallPatches().size()));
    for (std::size_t i = 0; i < cloud.wallPatches().size(); ++i)
        patches->SetValue(static_cast<vtkIdType>(i), cloud.wallPatches()[i]);
    fieldData->AddArray(patches);
    return poly;
}

// ---------------------------------------------------------------------------------------------------
// Reading

vtkSmartPointer<vtkPolyData> readPolyData(const fs::path& file, bool withPointData) {
    const SourceLocation where{file.string()};
    std::error_code ec;
    if (!fs::exists(file, ec)) throw InputError::syntax(where, "cannot read the cloud: no such file");
    if (!fs::is_regular_file(file, ec)) throw InputError::syntax(where, "cannot read the cloud: not a regular file");

    const std::string failure = "cannot read the cloud as VTK XML PolyData: ";
    VtkMessageCapture messages;
    checkCloudFile(file, where, messages);
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName(file.c_str());
    try {
        if (!withPointData) {
            // The array list is only known once the header is read; then skip reading the arrays.
            reader->UpdateInformation();
            if (!messages.failed()) reader->GetPointDataArraySelection()->DisableAllArrays();
        }
        if (!messages.failed()) reader->Update();
    } catch (const std::exception& e) {
        // A corrupt size in a header makes VTK attempt an absurd allocation, which throws.
        throw InputError::syntax(where, failure + (messages.failed() ? messages.error() : std::string(e.what())));
    }
    if (messages.failed()) throw InputError::syntax(where, failure + messages.error());
    for (const std::string& warning : messages.warnings())
        Log::warning(file.string() + ": " + warning);

    vtkSmartPointer<vtkPolyData> poly = reader->GetOutput();
    if (!poly) throw InputError::syntax(where, "cannot read the cloud as VTK XML PolyData");
    return poly;
}

// Assumes the XML names; the writer maps VTK types to them by size and signedness.
enum class Word { int32, int64, float64 };

const char* wordName(Word word) {
    switch (word) {
    case Word::int32:
        return "Int32";
    case Word::int64:
        return "Int64";
    case Word::float64:
        return "Float64";
    }
    return "?";
}

bool hasWord(vtkDataArray* array, Word word) {
    const int type = array->GetDataType();
    const int size = array->GetDataTypeSize();
    switch (word) {
    case Word::int32:
        return size == 4 && (type == VTK_INT || type == VTK_LONG);
    case Word::int64:
        return size == 8 && (type == VTK_LONG || type == VTK_LONG_LONG || type == VTK_ID_TYPE);
    case Word::float64:
        return type == VTK_DOUBLE;
    }
    return false;
}

std::string describe(vtkAbstractArray* array) {
    std::ostringstream s;
    s << array->GetDataTypeAsString() << " with " << array->GetNumberOfComponents() << " component(s) and "
      << array->GetNumberOfTuples() << " tuple(s)";
    return s.str();
}

// The array `name` of `data`, checked for type, components and tuples.
vtkDataArray* requireArray(vtkFieldData* data, const char* name, const char* where, Word word, int components,
                           vtkIdType tuples, const SourceLocation& file) {
    std::ostringstream expected;
    expected << "a " << where << " array '" << name << "' of " << wordName(word) << " with " << components
             << " component(s) and " << tuples << " tuple(s)";
    vtkAbstractArray* abstract = data ? data->GetAbstractArray(name) : nullptr;
    if (!abstract) throw InputError(file, name, expected.str(), "none");
    vtkDataArray* array = vtkDataArray::SafeDownCast(abstract);
    if (!array || !hasWord(array, word) || array->GetNumberOfComponents() != components ||
        array->GetNumberOfTuples() != tuples || !array->HasStandardMemoryLayout())
        throw InputError(file, name, expected.str(), describe(abstract));
    return array;
}

// A read-only view of one VTK array's values. VTK's Int64 may be long long where std::int64_t is
// long: the same bytes but distinct types, so values are read with memcpy (a plain load once compiled).
template <class T> class RawValues {
public:
    explicit RawValues(vtkDataArray* array) : bytes_(static_cast<const unsigned char*>(array->GetVoidPointer(0))) {
        CONFLUX_ASSERT(array->GetDataTypeSize() == sizeof(T));
    }
    T operator[](std::size_t i) const {
        T value;
        std::memcpy(&value, bytes_ + i * sizeof(T), sizeof(T));
        return value;
    }

private:
    const unsigned char* bytes_;
};

// Three-component vectors as Vec<D>; in 2D the z component must be zero, or data would be lost.
template <int D> class RawVectors {
public:
    RawVectors(vtkDataArray* array, std::string name, const SourceLocation& file)
        : xyz_(static_cast<const double*>(array->GetVoidPointer(0))), name_(std::move(name)), file_(file) {}
    Vec<D> operator[](std::size_t i) const {
        const double* p = xyz_ + 3 * i;
        if (D == 2 && p[2] != 0.0) {
            std::ostringstream got;
            got.precision(17);
            got << "z = " << p[2] << " at point " << i;
            throw InputError(file_, name_, "z = 0 in a 2D cloud", got.str());
        }
        Vec<D> v;
        for (int d = 0; d < D; ++d)
            v[d] = p[d];
        return v;
    }

private:
    const double* xyz_;
    std::string name_;
    const SourceLocation& file_;
};

// "nan at point 7", "(0.5 inf) at point 2": a value out of its domain, for messages.
std::string outOf(double value, std::size_t point) {
    std::ostringstream s;
    s.precision(17);
    s << value << " at point " << point;
    return s.str();
}

template <int D> std::string outOf(const Vec<D>& x, std::size_t point) {
    std::ostringstream s;
    s.precision(17);
    s << '(';
    for (int d = 0; d < D; ++d)
        s << (d ? " " : "") << x[d];
    s << ") at point " << point;
    return s.str();
}

// Named fields with a domain, checked on reading (flow's FlowFieldNames spells the same names): the representative
// masses (libraries/masses) and the point volumes (libraries/volumes). A negative or NaN value would go on silently
// into every mass or volume sum: isolated points keep their stored volume (METHOD §6.5), and the masses start from
// the stored ones.
struct BoundedField {
    const char* name;
    const char* expected;
};
constexpr std::array<BoundedField, 2> boundedFields = {
    {{"mass", "representative masses >= 0 and finite"}, {"volume", "point volumes >= 0 and finite"}}};

// How far a wall point's normal may be from unit length. The wall rows' slip and Neumann conditions take the normal
// as unit, and a zero one makes them singular. The generator normalises every normal and moving walls turn them by
// rotations: in the tutorials' clouds, at every written time, |n| - 1 is at most 1.1e-16 on fixed walls, 8.4e-15 on
// stirredTank's paddle after 1.5 s of turning and 2.6e-14 in movingTank3D, so this bound catches hand edits and
// damage, never a long run's round-off.
constexpr double unitNormalTolerance = 1e-6;

// "an index into the 3 wallPatches (0 to 2: tank, left wall, screw-1)": what a wall point's patch must be.
std::string wallPatchExpectation(const std::vector<std::string>& patches) {
    if (patches.empty()) return "an index into wallPatches at a wall point, but the file's wallPatches list is empty";
    std::string names;
    for (const std::string& name : patches)
        names += (names.empty() ? "" : ", ") + name;
    return "an index into the " + std::to_string(patches.size()) + " wallPatches (0 to " +
           std::to_string(patches.size() - 1) + ": " + names + ") at a wall point";
}

// "an interior point", "a wall point": a kind as messages name it.
std::string kindPoint(PointKind kind) {
    const std::string name = toString(kind);
    return (name.find_first_of("aeiou") == 0 ? "an " : "a ") + name + " point";
}

// A point whose kind contradicts its other columns: a wall point must name its wall surface (the solver picks its
// boundary condition and motion by that index) and carry an outward unit normal; every other point lies on no wall
// patch (Cloud.hpp: patch -1), and its normal, where it has one, is finite.
template <int D>
void checkRole(PointKind kind, std::int32_t patch, const Vec<D>& normal, std::size_t point,
               const std::vector<std::string>& patches, const SourceLocation& file) {
    const std::string at = " at point " + std::to_string(point);
    if (kind == PointKind::wall) {
        if (patch < 0) throw InputError(file, "patch", wallPatchExpectation(patches), std::to_string(patch) + at);
        const double length = normal.norm();
        if (!(std::abs(length - 1) <= unitNormalTolerance)) {
            std::ostringstream got;
            got.precision(17);
            got << outOf(normal, point) << " (a wall point, |n| = " << length << ")";
            throw InputError(file, "normal", "a unit normal at a wall point (|n| = 1 within 1e-6)", got.str());
        }
        return;
    }
    if (patch >= 0)
        throw InputError(file, "patch", "-1 at " + kindPoint(kind) + " (only wall points lie on a wall patch)",
                         std::to_string(patch) + " ('" + patches[static_cast<std::size_t>(patch)] + "')" + at);
    if (!normal.allFinite())
        throw InputError(file, "normal", "finite normals", outOf(normal, point) + " (" + kindPoint(kind) + ")");
}

int fieldDimension(vtkPolyData* poly, const SourceLocation& file) {
    vtkDataArray* array = requireArray(poly->GetFieldData(), "dimension", "field-data", Word::int32, 1, 1, file);
    const int dimension = RawValues<std::int32_t>(array)[0];
    if (dimension != 2 && dimension != 3) throw InputError(file, "dimension", "2 or 3", std::to_string(dimension));
    return dimension;
}

double fieldTime(vtkPolyData* poly, const SourceLocation& file) {
    vtkDataArray* array = requireArray(poly->GetFieldData(), "time", "field-data", Word::float64, 1, 1, file);
    return RawValues<double>(array)[0];
}

std::vector<std::string> fieldWallPatches(vtkPolyData* poly, const SourceLocation& file) {
    vtkAbstractArray* abstract = poly->GetFieldData()->GetAbstractArray("wallPatches");
    vtkStringArray* array = vtkStringArray::SafeDownCast(abstract);
    if (!array || array->GetNumberOfComponents() != 1)
        throw InputError(file, "wallPatches", "a field-data string array 'wallPatches'",
                         abstract ? describe(abstract) : "none");
    std::vector<std::string> names(static_cast<std::size_t>(array->GetNumberOfValues()));
    for (vtkIdType i = 0; i < array->GetNumberOfValues(); ++i)
        names[static_cast<std::size_t>(i)] = array->GetValue(i);
    return names;
}

template <int D> Cloud<D> toCloud(vtkPolyData* poly, const SourceLocation& file) {
    const int dimension = fieldDimension(poly, file);
    if (dimension != D)
        throw InputError(file, "dimension", "a " + std::to_string(D) + "D cloud", std::to_string(dimension) + "D");

    Cloud<D> cloud;
    cloud.wallPatches() = fieldWallPatches(poly, file);

    vtkPoints* points = poly->GetPoints();
    const vtkIdType n = points ? points->GetNumberOfPoints() : 0;
    if (n > 0 && (points->GetDataType() != VTK_DOUBLE || !points->GetData()->HasStandardMemoryLayout()))
        throw InputError(file, "Points", "Float64 coordinates", points->GetData()->GetDataTypeAsString());

    // Every array is checked before any is copied, and values go straight from VTK's arrays into the
    // cloud's columns: for a million points, extra copies cost more than parsing the file.
    vtkPointData* pointData = poly->GetPointData();
    vtkDataArray* kindArray = requireArray(pointData, "kind", "point-data", Word::int32, 1, n, file);
    vtkDataArray* normalArray = requireArray(pointData, "normal", "point-data", Word::float64, 3, n, file);
    vtkDataArray* hArray = requireArray(pointData, "h", "point-data", Word::float64, 1, n, file);
    vtkDataArray* idArray = requireArray(pointData, "id", "point-data", Word::int64, 1, n, file);
    vtkDataArray* patchArray = requireArray(pointData, "patch", "point-data", Word::int32, 1, n, file);

    std::vector<std::pair<std::string, vtkDataArray*>> fields;
    for (int a = 0; a < pointData->GetNumberOfArrays(); ++a) {
        vtkAbstractArray* abstract = pointData->GetAbstractArray(a);
        const std::string name = abstract->GetName() ? abstract->GetName() : "";
        if (isCoreArray(name)) continue;
        const char* expected =
            "a named field: a Float64 point-data array with 1 or 3 components and one tuple per point";
        if (name.empty()) throw InputError(file, "(unnamed array)", expected, describe(abstract));
        if (std::any_of(fields.begin(), fields.end(), [&](const auto& f) { return f.first == name; }))
            throw InputError(file, name, "one point-data array of that name", "two");
        vtkDataArray* array = vtkDataArray::SafeDownCast(abstract);
        const int components = array ? array->GetNumberOfComponents() : 0;
        if (!array || !hasWord(array, Word::float64) || (components != 1 && components != 3) ||
            array->GetNumberOfTuples() != n || !array->HasStandardMemoryLayout())
            throw InputError(file, name, expected, describe(abstract));
        fields.emplace_back(name, array);
    }

    if (n == 0) {
        for (const auto& [name, array] : fields) {
            if (array->GetNumberOfComponents() == 1)
                cloud.scalarField(name);
            else
                cloud.vectorField(name);
        }
        return cloud;
    }

    const RawVectors<D> positions(points->GetData(), "Points", file);
    const RawValues<std::int32_t> kinds(kindArray);
    const RawVectors<D> normals(normalArray, "normal", file);
    const RawValues<double> h(hArray);
    const RawValues<std::int64_t> ids(idArray);
    const RawValues<std::int32_t> patch(patchArray);
    const auto nPatches = static_cast<std::int32_t>(cloud.wallPatches().size());
    cloud.reserve(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
        const Vec<D> x = positions[i];
        if (!x.allFinite()) throw InputError(file, "Points", "finite coordinates", outOf(x, i));
        const double hi = h[i];
        if (!(hi > 0) || !std::isfinite(hi)) throw InputError(file, "h", "a spacing h > 0 and finite", outOf(hi, i));
        const std::int32_t kind = kinds[i];
        if (kind < 0 || kind > static_cast<std::int32_t>(PointKind::outflow))
            throw InputError(file, "kind", "0 (interior) to 4 (outflow)",
                             std::to_string(kind) + " at point " + std::to_string(i));
        const std::int32_t p = patch[i];
        if (p < -1 || p >= nPatches)
            throw InputError(file, "patch", "-1 or an index into the " + std::to_string(nPatches) + " wallPatches",
                             std::to_string(p) + " at point " + std::to_string(i));
        const Vec<D> n = normals[i];
        checkRole<D>(static_cast<PointKind>(kind), p, n, i, cloud.wallPatches(), file);
        cloud.add(x, static_cast<PointKind>(kind), n, hi, ids[i], p);
    }

    std::vector<std::int64_t> sorted = cloud.ids();
    std::sort(sorted.begin(), sorted.end());
    if (auto dup = std::adjacent_find(sorted.begin(), sorted.end()); dup != sorted.end())
        throw InputError(file, "id", "unique point ids", "id " + std::to_string(*dup) + " more than once");

    for (const auto& [name, array] : fields) {
        if (array->GetNumberOfComponents() == 1) {
            std::vector<double>& field = cloud.scalarField(name);
            const auto* values = static_cast<const double*>(array->GetVoidPointer(0));
            std::copy(values, values + n, field.begin());
            for (const BoundedField& bounded : boundedFields) {
                if (name != bounded.name) continue;
                const auto bad =
                    std::find_if(field.begin(), field.end(), [](double m) { return !(m >= 0) || !std::isfinite(m); });
                if (bad != field.end())
                    throw InputError(file, name, bounded.expected,
                                     outOf(*bad, static_cast<std::size_t>(bad - field.begin())));
            }
        } else {
            std::vector<Vec<D>>& field = cloud.vectorField(name);
            const RawVectors<D> values(array, name, file);
            for (std::size_t i = 0; i < field.size(); ++i)
                field[i] = values[i];
        }
    }
    return cloud;
}

// vtkXMLWriter writes into its protected `Stream` when a subclass sets it (VTK's own parallel
// writers do so) instead of opening FileName or a string. VTK rewinds that stream to 0 and seeks
// within it to fill in the appended-data offsets, so it must be a fresh, seekable stream.
class StreamPolyDataWriter : public vtkXMLPolyDataWriter {
public:
    static StreamPolyDataWriter* New();

    void setStream(std::ostream& os) { this->Stream = &os; }
};

vtkStandardNewMacro(StreamPolyDataWriter);

void runWriter(vtkXMLPolyDataWriter* writer, vtkPolyData* poly) {
    VtkMessageCapture messages;
    writer->SetInputData(poly);
    // Appended raw binary: no base64 inflation, and bytes go out exactly as they are in memory.
    // Uncompressed, because field values rarely compress and a million points must write in well
    // under a second.
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetHeaderTypeToUInt64(); // blocks past 4 GiB
    writer->SetCompressorTypeToNone();
    if (!writer->Write() || messages.failed() || writer->GetErrorCode() != 0)
        throw RuntimeError("cannot serialise the cloud as VTK XML PolyData: " +
                           (messages.failed() ? messages.error() : std::string("the VTK writer failed")));
}

// The shortest decimal that reads back as the same double: exact, and "0.05" rather than
// "0.050000000000000003".
std::string shortest(double value) {
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return std::string(buffer.data(), result.ptr);
}

} // namespace

template <int D> void writeCloud(const Cloud<D>& cloud, std::ostream& os, double time) {
    vtkSmartPointer<vtkPolyData> poly = toPolyData(cloud, time);
    // Through a string: the caller's stream need not be seekable, nor start empty.
    auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    writer->WriteToOutputStringOn();
    runWriter(writer, poly);

    const std::string text = writer->GetOutputString();
    os.write(text.data(), static_cast<std::streamsize>(text.size()));
    os.flush();
    // A stream that failed would otherwise be a silently lost time step.
    if (!os) throw RuntimeError("cannot write the cloud: the output stream failed");
}

template <int D> void writeCloud(const Cloud<D>& cloud, const fs::path& file, double time) {
    writeAtomically(file, [&](std::ostream& os) {
        vtkSmartPointer<vtkPolyData> poly = toPolyData(cloud, time);
        auto writer = vtkSmartPointer<StreamPolyDataWriter>::New();
        // Straight into the fresh temporary file rather than through VTK's string output, which
        // copies the whole file three more times (string-stream growth, str(), GetOutputString):
        // several times slower for a million points. The bytes are the same.
        writer->setStream(os);
        try {
            runWriter(writer, poly);
        } catch (const RuntimeError&) {
            // VTK's own message is a dump of its pipeline request; the stream's failure is the cause to name
            // (writeAtomically adds the system's reason: a size limit, a full disk).
            if (!os) throw RuntimeError("cannot write the cloud: the output stream failed");
            throw;
        }
        if (!os) throw RuntimeError("cannot write the cloud: the output stream failed");
    });
}

template <int D> Cloud<D> readCloud(const fs::path& file) {
    vtkSmartPointer<vtkPolyData> poly = readPolyData(file, true);
    return toCloud<D>(poly, SourceLocation{file.string()});
}

int readCloudDimension(const fs::path& file) {
    vtkSmartPointer<vtkPolyData> poly = readPolyData(file, false);
    return fieldDimension(poly, SourceLocation{file.string()});
}

double readCloudTime(const fs::path& file) {
    vtkSmartPointer<vtkPolyData> poly = readPolyData(file, false);
    return fieldTime(poly, SourceLocation{file.string()});
}

void writePvd(const fs::path& caseDir) {
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\">\n"
        << "  <Collection>\n";
    for (const TimeDirectory& t : Case(caseDir).times()) {
        std::error_code ec;
        if (!fs::is_regular_file(caseDir / t.name / "cloud.vtp", ec)) continue;
        xml << "    <DataSet timestep=\"" << shortest(t.time) << "\" part=\"0\" file=\"" << t.name
            << "/cloud.vtp\"/>\n";
    }
    xml << "  </Collection>\n"
        << "</VTKFile>\n";
    const std::string text = xml.str();
    writeAtomically(caseDir / "cloud.pvd", [&](std::ostream& os) { os << text; });
}

template void writeCloud<2>(const Cloud<2>&, const fs::path&, double);
template void writeCloud<3>(const Cloud<3>&, const fs::path&, double);
template void writeCloud<2>(const Cloud<2>&, std::ostream&, double);
template void writeCloud<3>(const Cloud<3>&, std::ostream&, double);
template Cloud<2> readCloud<2>(const fs::path&);
template Cloud<3> readCloud<3>(const fs::path&);

} // namespace conflux
