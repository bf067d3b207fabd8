// SPDX-License-Identifier: GPL-3.0-or-later
#include "gfdm/StencilSettings.hpp"

namespace conflux {

const char* toString(NeumannTreatment treatment) {
    switch (treatment) {
    case NeumannTreatment::embedded:
        return "embedded";
    case NeumannTreatment::rowReplacement:
        return "rowReplacement";
    }
    return "?";
}

const Keys& gfdmSchemesKeys() {
    static const Keys stencil = [] {
        Keys k("stencil", "Weighted least-squares stencils of the GFDM operators (METHOD.md §3)");
        k.word("basis",
               "polynomial basis the stencils reproduce exactly (complete quadratic: 6 monomials in 2D, 10 in 3D)")
            .defaultValue("quadratic")
            .oneOf({"quadratic"});
        // Below ~4 the Laplacian loses the M-matrix sign pattern, above ~20 the stencil degenerates to
        // the nearest ring (METHOD §3.3: acceptable 6.25-12.5).
        k.scalar("weightCoeff", "c_W of the weight W = exp(-c_W r^2/h^2)").defaultValue("10").positive().max(50);
        k.scalar("widenFactor", "support radius / h of the first fallback for points whose stencil fails")
            .defaultValue("1.25")
            .min(1, false)
            .max(3);
        k.scalar("maxCondition", "largest accepted condition number of a point's scaled least-squares matrix")
            .defaultValue("1e10")
            .min(10)
            .max(1e14);
        k.word("neumann", "how Neumann/Robin data enter a row: embedded in the stencil, or the normal-derivative row")
            .defaultValue("embedded")
            .oneOf({"embedded", "rowReplacement"});
        return k;
    }();
    static const Keys keys = [] {
        Keys k("gfdmSchemes", "GFDM discretisation settings (system/gfdmSchemes)");
        k.dict("stencil", "stencil construction", stencil).defaultValue("{}");
        return k;
    }();
    return keys;
}

StencilSettings readStencilSettings(const Dictionary& gfdmSchemes) {
    const Dictionary d = gfdmSchemesKeys().check(gfdmSchemes);
    const Dictionary& s = d.subDict("stencil");
    StencilSettings out;
    out.weightCoeff = s.get<double>("weightCoeff");
    out.widenFactor = s.get<double>("widenFactor");
    out.maxCondition = s.get<double>("maxCondition");
    out.neumann =
        s.get<std::string>("neumann") == "embedded" ? NeumannTreatment::embedded : NeumannTreatment::rowReplacement;
    return out;
}

} // namespace conflux
