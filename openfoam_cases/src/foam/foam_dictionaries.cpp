#include "foam/foam_dictionaries.hpp"

#include <fmt/format.h>

#include <regex>
#include <stdexcept>

namespace dmhs::foam {

namespace {
// Inlet/outlet set-up: the area-averaged (kinematic) pressure on both sections, whose
// difference is the pressure drop across the domain.
std::string section_pressures() {
  std::string out;
  for (const char* patch : {"inlet", "outlet"})
    out += fmt::format(R"foam(    {0}Pressure
    {{
        type            surfaceFieldValue;
        libs            ("libfieldFunctionObjects.so");
        writeControl    timeStep;
        writeInterval   1;
        log             false;
        writeFields     false;
        regionType      patch;
        name            {0};
        operation       areaAverage;
        fields          (p);
    }}
)foam",
                       patch);
  return out;
}
}  // namespace

std::string control_dict(const CaseSetup& c) {
  std::string probes;
  for (const auto& p : c.probes) probes += fmt::format("            ({:.9g} {:.9g} {:.9g})\n", p[0], p[1], p[2]);
  return foam_header("dictionary", "controlDict", "system") +
         fmt::format(R"foam(application     pimpleFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         {end:.9g};
deltaT          {dt:.6g};
writeControl    adjustableRunTime;
writeInterval   {wi:.9g};
purgeWrite      0;
writeFormat     ascii;
writePrecision  10;
writeCompression off;
timeFormat      general;
timePrecision   10;
runTimeModifiable false;
adjustTimeStep  {adjust};
maxCo           {co:.6g};
maxDeltaT       {maxdt:.6g};

functions
{{
    probes
    {{
        type            probes;
        libs            ("libsampling.so");
        writeControl    timeStep;
        writeInterval   1;
        fields          (U p);
        probeLocations
        (
{probes}        );
    }}
    // The volume-mean velocity: the flow rate Q = <u> A_fluid / Lx per unit depth.
    volumeMeanU
    {{
        type            volFieldValue;
        libs            ("libfieldFunctionObjects.so");
        writeControl    timeStep;
        writeInterval   1;
        log             false;
        writeFields     false;
        regionType      all;
        operation       volAverage;
        fields          (U);
    }}
{sections}    // |devReff| = |2 nu dev(D)| = 2 nu sqrt(D:D) in incompressible flow, so the shear
    // stress tau = mu sqrt(2 D:D) = rho |devReff| / sqrt 2, averaged in time above.
    devReff
    {{
        type            turbulenceFields;
        libs            ("libfieldFunctionObjects.so");
        fields          (devReff);
        writeControl    writeTime;
    }}
    magDevReff
    {{
        type            mag;
        libs            ("libfieldFunctionObjects.so");
        field           turbulenceProperties:devReff;
        writeControl    writeTime;
    }}
    gradU
    {{
        type            grad;
        libs            ("libfieldFunctionObjects.so");
        field           U;
        writeControl    writeTime;
    }}
    wallShearStress
    {{
        type            wallShearStress;
        libs            ("libfieldFunctionObjects.so");
        writeControl    writeTime;
        patches         ({patches});
    }}
    // Last: it averages fields the function objects above compute.
    average
    {{
        type            fieldAverage;
        libs            ("libfieldFunctionObjects.so");
        writeControl    writeTime;
        timeStart       {avg:.9g};
        restartOnRestart true;  // a continuation (dmhs foam run --until-steady) averages afresh
        fields
        (
            U {{ mean on; prime2Mean on; base time; }}
            p {{ mean on; prime2Mean off; base time; }}
            "mag(turbulenceProperties:devReff)" {{ mean on; prime2Mean off; base time; }}
        );
    }}
}}
)foam",
                     fmt::arg("end", c.end_time), fmt::arg("dt", c.initial_dt), fmt::arg("wi", c.write_interval),
                     fmt::arg("co", c.max_courant), fmt::arg("adjust", c.fixed_dt ? "no" : "yes"), fmt::arg("maxdt", c.max_dt > 0 ? c.max_dt : c.write_interval), fmt::arg("probes", probes),
                     fmt::arg("avg", c.average_start), fmt::arg("patches", c.has_leaflets ? "walls leaflets" : "walls"),
                     fmt::arg("sections", c.periodic ? std::string() : section_pressures()));
}

std::string fv_schemes() {
  return foam_header("dictionary", "fvSchemes", "system") + R"foam(ddtSchemes      { default backward; }
gradSchemes     { default Gauss linear; }
divSchemes
{
    default         none;
    div(phi,U)      Gauss linear;
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes   { default corrected; }
wallDist        { method meshWave; }
)foam";
}

std::string fv_solution() {
  return foam_header("dictionary", "fvSolution", "system") + R"foam(solvers
{
    p
    {
        solver          GAMG;
        smoother        GaussSeidel;
        tolerance       1e-8;
        relTol          0.01;
    }
    pFinal
    {
        $p;
        relTol          0;
    }
    "(U|UFinal)"
    {
        solver          smoothSolver;
        smoother        symGaussSeidel;
        tolerance       1e-9;
        relTol          0;
    }
}
PIMPLE
{
    nOuterCorrectors 1;
    nCorrectors     2;
    nNonOrthogonalCorrectors 1;
    pRefCell        0;
    pRefValue       0;
}
)foam";
}

std::string transport_properties(const CaseSetup& c) {
  return foam_header("dictionary", "transportProperties", "constant") +
         fmt::format("transportModel  Newtonian;\nnu              {:.10g};\n", c.nu);
}

std::string turbulence_properties() {
  return foam_header("dictionary", "turbulenceProperties", "constant") + "simulationType  laminar;\n";
}

std::string fv_options(const CaseSetup& c) {
  if (!c.periodic || c.prescribed_jump) return foam_header("dictionary", "fvOptions", "constant");
  return foam_header("dictionary", "fvOptions", "constant") +
         fmt::format(R"foam(// The particle run's flux controller: a uniform body force adjusted every step so that
// the volume-mean x velocity stays at Ubar = U 2 Z Lx / A_fluid, i.e. the flow rate
// through a section at 2 Z U, as in the particle run.
drive
{{
    type            meanVelocityForce;
    selectionMode   all;
    fields          (U);
    Ubar            ({:.10g} 0 0);
    relaxation      1.0;
}}
)foam",
                     c.mean_velocity);
}

std::string velocity_field(const CaseSetup& c, const std::string& internal, const std::string& inlet) {
  const std::string sections =
      c.periodic ? "    inlet  { type cyclicAMI; }\n    outlet { type cyclicAMI; }\n"
                 : fmt::format("    inlet  {{ type fixedValue; value {}; }}\n"
                               "    outlet {{ type inletOutlet; inletValue uniform (0 0 0); value uniform (0 0 0); }}\n",
                               inlet);
  return foam_header("volVectorField", "U", "0") +
         fmt::format("dimensions      [0 1 -1 0 0 0 0];\ninternalField   {};\nboundaryField\n{{\n"
                     "    frontAndBack {{ type empty; }}\n    walls {{ type noSlip; }}\n{}{}}}\n",
                     internal, c.has_leaflets ? "    leaflets { type noSlip; }\n" : "", sections);
}

namespace {
// The pressure jump carried by one side of the cyclic pair. uniformJumpAMI evaluates
// the jump of the pair's owner and applies its negative on the other side, so each
// side is given its own sign: -g Lx on the inlet (x = 0), +g Lx on the outlet
// (x = Lx), which drives the flow towards +x (the direction is checked by the ctest
// against exact Poiseuille flow: the opposite signs give u = -u_exact).
std::string jump_patch(const CaseSetup& c, double sign) {
  const std::string table =
      c.jump_amplitude != 0
          ? fmt::format("jumpTable sine;\n        jumpTableCoeffs {{ amplitude {:.12g}; frequency {:.12g}; scale 1; "
                        "level {:.12g}; t0 {:.12g}; }}",
                        sign * c.jump_amplitude, c.jump_frequency, sign * c.jump_level, c.jump_t0)
          : fmt::format("jumpTable constant {:.12g};", sign * c.jump_level);
  return fmt::format("{{\n        type uniformJumpAMI;\n        patchType cyclicAMI;\n        {}\n        value uniform 0;\n    }}",
                     table);
}
}  // namespace

std::string pressure_field(const CaseSetup& c) {
  std::string sections = c.periodic ? "    inlet  { type cyclicAMI; }\n    outlet { type cyclicAMI; }\n"
                                    : "    inlet  { type zeroGradient; }\n    outlet { type fixedValue; value uniform 0; }\n";
  if (c.periodic && c.prescribed_jump)
    sections = fmt::format("    inlet  {}\n    outlet {}\n", jump_patch(c, -1.0), jump_patch(c, 1.0));
  return foam_header("volScalarField", "p", "0") +
         fmt::format("dimensions      [0 2 -2 0 0 0 0];\ninternalField   uniform 0;\nboundaryField\n{{\n"
                     "    frontAndBack {{ type empty; }}\n    walls {{ type zeroGradient; }}\n{}{}}}\n",
                     c.has_leaflets ? "    leaflets { type zeroGradient; }\n" : "", sections);
}

std::string retype_boundary(const std::string& file, const CaseSetup& c) {
  auto entry = [&](const std::string& patch) -> std::string {
    if (patch == "frontAndBack") return "type            empty;\n        inGroups        List<word> 1(empty);";
    if (patch == "walls" || patch == "leaflets")
      return "type            wall;\n        inGroups        List<word> 1(wall);";
    if (patch == "inlet" || patch == "outlet") {
      if (!c.periodic) return "type            patch;";
      const bool in = patch == "inlet";
      return fmt::format(
          "type            cyclicAMI;\n        inGroups        List<word> 1(cyclicAMI);\n        matchTolerance  "
          "0.0001;\n        neighbourPatch  {};\n        transform       translational;\n        separationVector "
          "({:.12g} 0 0);",
          in ? "outlet" : "inlet", in ? c.section_shift : -c.section_shift);
    }
    throw std::runtime_error("unexpected patch '" + patch + "' in constant/polyMesh/boundary");
  };
  // Each patch block: name { type patch; physicalType patch; nFaces N; startFace S; }
  const std::regex block(R"((\n\s*)(\w+)(\s*\{)\s*type\s+\w+;\s*(physicalType\s+\w+;)?)");
  std::string out;
  std::size_t last = 0;
  int patches = 0;
  for (auto it = std::sregex_iterator(file.begin(), file.end(), block); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    out += file.substr(last, static_cast<std::size_t>(m.position()) - last);
    out += m[1].str() + m[2].str() + m[3].str() + "\n        " + entry(m[2].str());
    last = static_cast<std::size_t>(m.position() + m.length());
    ++patches;
  }
  out += file.substr(last);
  if (patches == 0) throw std::runtime_error("no patches found in constant/polyMesh/boundary");
  return out;
}

}  // namespace dmhs::foam
