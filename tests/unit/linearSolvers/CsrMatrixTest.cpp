// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/CsrMatrix.hpp"

#include "LinearSolversTestSupport.hpp"
#include "TestMatrices.hpp"
#include "core/Error.hpp"

#include <gtest/gtest.h>

using namespace conflux;

TEST(CsrMatrix, FillsRowsInAnyOrderAfterSettingRowSizes) {
    CsrMatrix A(3);
    const std::vector<LocalIndex> sizes{2, 3, 2};
    A.setRowSizes(sizes);
    for (LocalIndex i : {2, 0, 1}) {
        CsrMatrix::Row r = A.row(i);
        for (std::size_t k = 0; k < r.columns.size(); ++k) {
            r.columns[k] = std::max<GlobalIndex>(0, std::min<GlobalIndex>(2, i - 1)) + GlobalIndex(k);
            r.values[k] = r.columns[k] == i ? 2.0 : -1.0;
        }
    }
    EXPECT_TRUE(A.complete());
    EXPECT_EQ(A.nonzeros(), 7);
    EXPECT_NO_THROW(A.validate());
    const std::vector<double> x{1, 2, 3};
    std::vector<double> y(3);
    A.multiply(x, y);
    EXPECT_EQ(y, (std::vector<double>{0, 0, 4}));
}

TEST(CsrMatrix, AppendedRowsMatchTheEigenConversion) {
    const CsrMatrix A = test::gridOperator(2, 4, 1.0);
    ASSERT_TRUE(A.complete());
    const auto E = A.toEigen();
    const std::vector<double> x = test::exactSolution(2, 4);
    const Eigen::VectorXd ye = E * Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(x.size()));
    const std::vector<double> y = test::times(A, x);
    for (std::size_t i = 0; i < y.size(); ++i)
        EXPECT_NEAR(y[i], ye[Eigen::Index(i)], 1e-14);
}

TEST(CsrMatrix, RefillingKeepsCapacityAndReplacesContents) {
    CsrMatrix A = test::gridOperator(2, 5);
    const double* before = A.values().data();
    A.clear();
    EXPECT_EQ(A.filledRows(), 0);
    for (LocalIndex i = 0; i < A.rows(); ++i) {
        const GlobalIndex c[] = {i};
        const double v[] = {1.0};
        A.appendRow(c, v);
    }
    EXPECT_EQ(A.values().data(), before);
    EXPECT_EQ(A.nonzeros(), A.rows());
    EXPECT_NO_THROW(A.validate());
}

// A system assembled afresh every time step with a few rows more or fewer (meshfreeFoam's pressure and
// viscous matrices): reset() takes the new size and the refill reuses the storage.
TEST(CsrMatrix, ResetToAnotherSizeKeepsTheStorageAndRefillsCompletely) {
    CsrMatrix A = test::gridOperator(2, 5);
    const double* before = A.values().data();
    A.reset(4);
    EXPECT_EQ(A.rows(), 4);
    EXPECT_EQ(A.globalRows(), 4);
    EXPECT_EQ(A.filledRows(), 0);
    EXPECT_FALSE(A.complete());
    A.setRowSizes(std::vector<LocalIndex>{1, 1, 1, 1});
    for (LocalIndex i = 0; i < 4; ++i) {
        const CsrMatrix::Row r = A.row(i);
        r.columns[0] = i;
        r.values[0] = i + 1.0;
    }
    EXPECT_EQ(A.values().data(), before);
    EXPECT_NO_THROW(A.validate());
    std::vector<double> y(4);
    A.multiply(std::vector<double>{1, 1, 1, 1}, y);
    EXPECT_EQ(y, (std::vector<double>{1, 2, 3, 4}));
    A.reset(10, 4, 3); // a rank's part
    EXPECT_EQ(A.firstRow(), 4);
    EXPECT_FALSE(A.isSerial());
    EXPECT_THROW(A.reset(10, 8, 3), RuntimeError);
}

TEST(CsrMatrix, ValidateNamesTheRowOfEachDefect) {
    CsrMatrix missingDiagonal(2);
    missingDiagonal.appendRow(std::vector<GlobalIndex>{0}, std::vector<double>{1});
    missingDiagonal.appendRow(std::vector<GlobalIndex>{0}, std::vector<double>{1});
    EXPECT_NE(runtimeError([&] { missingDiagonal.validate(); }).find("row 1 (local 1) has no diagonal"),
              std::string::npos);

    CsrMatrix repeated(1);
    repeated.appendRow(std::vector<GlobalIndex>{0, 0}, std::vector<double>{1, 2});
    EXPECT_NE(runtimeError([&] { repeated.validate(); }).find("column 0 twice"), std::string::npos);

    CsrMatrix outside(1);
    outside.appendRow(std::vector<GlobalIndex>{0, 3}, std::vector<double>{1, 2});
    EXPECT_NE(runtimeError([&] { outside.validate(); }).find("column 3 outside [0, 1)"), std::string::npos);

    CsrMatrix unfilled(2);
    EXPECT_NE(runtimeError([&] { unfilled.validate(); }).find("0 of 2 rows filled"), std::string::npos);
}

TEST(CsrMatrix, RejectsRowsBeyondItsPartAndMismatchedRows) {
    EXPECT_THROW(CsrMatrix(10, 8, 3), RuntimeError);
    CsrMatrix A(1);
    EXPECT_THROW(A.appendRow(std::vector<GlobalIndex>{0, 1}, std::vector<double>{1}), RuntimeError);
    A.appendRow(std::vector<GlobalIndex>{0}, std::vector<double>{1});
    EXPECT_THROW(A.appendRow(1), RuntimeError);
    CsrMatrix part(10, 4, 3);
    EXPECT_FALSE(part.isSerial());
    EXPECT_THROW(part.toEigen(), RuntimeError);
}
