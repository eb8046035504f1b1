/**
 * @class   vtkCVTFilter
 * @brief   centroidal Voronoi tessellation of a planar or volume domain
 *
 * vtkCVTFilter computes a centroidal Voronoi tessellation (CVT): sites
 * x_1..x_n in a domain Omega such that every site is the centroid (for the
 * density rho) of its Voronoi cell restricted to Omega. A CVT is a critical
 * point of the energy F(X) = sum_i \int_{Omega_i} rho(x) |x - x_i|^2, whose
 * gradient is dF/dx_i = 2 m_i (x_i - c_i). The filter minimises F by L-BFGS
 * (default, Liu, Wang, Levy et al. 2009) or Lloyd's method; the mathematics
 * lives in the VTK-free vtkCVT Core, this class only converts.
 *
 * Input 0 (required): the domain, planar or a volume. The rule:
 *  - a vtkUnstructuredGrid is a volume: a mesh of tetrahedra (hexahedra,
 *    voxels, wedges, pyramids and prisms are cut into tetrahedra; a
 *    mesher's boundary faces, edges and points beside them are left out;
 *    other 3D cells are an error). Negatively oriented tetrahedra are
 *    re-oriented; degenerate ones, non-conforming faces and non-finite
 *    points are errors.
 *  - an image (vtkImageData), a rectilinear or a structured grid is read
 *    as the mesh of its cells with its point data (so an image's scalars
 *    can be the density, see DensityArrayName): 3D cells (voxels) make a
 *    volume cut into tetrahedra, the 2D cells of a one-layer grid (pixels)
 *    a planar triangle mesh. Every Voronoi cell is clipped by each
 *    tetrahedron or triangle it meets: shrink a large image first
 *    (vtkImageShrink3D, vtkImageResample).
 *  - a vtkPolyData whose points lie in one plane (within 1e-6 of its
 *    bounding-box diagonal) is planar (2D), see below;
 *  - a vtkPolyData that is not planar is a volume when its polygons close a
 *    surface (every edge shared by two polygons, no lines): the solid it
 *    bounds, convex or not. Polygons are triangulated; the surface must be
 *    manifold, consistently orientable (either orientation), free of
 *    self-intersections and of non-zero volume. Non-convex solids are
 *    tetrahedralised once (TetGen, keeping the surface exact). A non-planar
 *    vtkPolyData that is not closed is an error saying both.
 * Planar domains, in any plane (it is fitted, the problem solved in 2D
 * plane coordinates and the results mapped back), are either
 *  - polygons and/or closed polyline loops (a polyline is closed when its
 *    first and last points coincide; loose line segments are chained into
 *    loops). Loops may be convex or not; a loop inside another is a hole, a
 *    loop inside a hole an island; a loop through one point twice is split
 *    there (this undoes the "keyhole" encoding of a polygon with a hole as
 *    one loop; zero-area bridges and spikes are dropped); or
 *  - a triangle mesh (polygons sharing edges, e.g. from vtkDelaunay2D or
 *    vtkTriangleFilter): the domain is the area it covers. With
 *    DensityArrayName such a mesh carries a piecewise-linear density.
 * Input 1 (optional): initial sites, any vtkPointSet whose points lie in the
 * domain (in its plane for a planar domain). Without it, NumberOfSites
 * random sites are drawn with probability proportional to rho from
 * RandomSeed.
 *
 * Outputs (RequestDataObject makes them; output 0's type follows the
 * domain's kind):
 *  - 0, the cells: for a planar domain a vtkPolyData, one polygon per
 *    connected piece of a restricted Voronoi cell (in a non-convex domain a
 *    cell can have several pieces). For a volume domain a
 *    vtkUnstructuredGrid of VTK_POLYHEDRON cells, each with its own points
 *    and outward faces, valid for vtkCellValidator (which in VTK 9.1 also
 *    demands convexity): a cell clipped by a convex domain is one
 *    polyhedron; in a non-convex domain (or with a density array) the
 *    pieces that the domain's tetrahedra cut are merged back wherever their
 *    union is convex, so a non-convex cell comes as a few convex
 *    polyhedra sharing seam faces. (Caveat: VTK 9.1's vtkCellValidator,
 *    through vtkPolyhedron::IsConvex, a seam count relative to the z axis,
 *    misjudges some convex cells with horizontal or vertical faces, e.g. 2
 *    of 60 cells in an axis-aligned cube; the same cells turned rigidly
 *    pass, and a direct check finds them convex to 1e-12.) Cell data for
 *    both: SiteId (vtkIdType),
 *    Mass (\int rho over the piece), Centroid (3 components), Energy
 *    (\int rho |x - x_i|^2 over the piece). Field data: Energy,
 *    GradientNorm, EffectiveGradientTolerance, Iterations, Evaluations
 *    (numbers), StopReason, StopMessage, Optimizer (strings), all of the
 *    final sites;
 *    with ComputeStability, SmallestHessianEigenvalue (double) and IsStable
 *    (int, 1 for a stable CVT).
 *    A domain that comes from an upstream filter is known only when that
 *    filter has run: on the first update output 0 may be replaced by an
 *    object of the other type (get it after Update(); consumers that
 *    demand one type, such as vtkXMLUnstructuredGridWriter, may need an
 *    Update() of this filter before their own first update).
 *  - 1, the sites: vtkPolyData with one vertex cell per site. Point data:
 *    Mass (m_i, summed over the cell's pieces), Gradient (dF/dx_i, 3
 *    components; in the plane for planar domains).
 *  - 2, the convergence history: vtkTable with one row per iteration (row 0
 *    is the initial sites): Iteration, Energy, GradientNorm, Evaluations
 *    (cumulative energy evaluations), Seconds (wall time).
 *
 * Stopping rule: the optimizer stops at |grad F| <= GradientTolerance x
 * (M L) / (M_0 L_0) (default ToleranceMode SCALED_TOLERANCE), M = \int rho
 * over the domain, L = |Omega|^(1/d), M_0 L_0 = 2^(d+1) the value of
 * [-1,1]^d with rho = 1: scale-free (the same iterations in metres or
 * millimetres, for rho or 10 rho), and exactly the paper's |grad F| <= 1e-7
 * on [-1,1]^d with rho = 1. ABSOLUTE_TOLERANCE gives |grad F| <=
 * GradientTolerance as given. Or it stops after MaximumNumberOfIterations,
 * or when the line search or the iterate stalls (StopReason says which).
 *
 * The filter reports progress every iteration (iteration / maximum) and
 * stops at the next iteration when AbortExecute is set (e.g. from a
 * ProgressEvent observer); the outputs then describe the sites reached.
 *
 * Bad input (an empty, degenerate or self-intersecting domain (but see
 * RepairLoops), a non-planar one that is not closed, an open or
 * non-manifold surface, wrong cell
 * types, degenerate tetrahedra, non-finite coordinates, a missing or
 * non-positive density, invalid sites or sites outside the domain,
 * out-of-range parameters) gives a vtkErrorMacro naming the problem, empty
 * outputs and a failed update; it never crashes.
 *
 * @sa
 * vtkVoronoi2D vtkDelaunay2D
 */

#ifndef vtkCVTFilter_h
#define vtkCVTFilter_h

#include "vtkCVTFiltersModule.h" // For export macro
#include "vtkDataObjectAlgorithm.h"

class vtkImplicitFunction;
class vtkPolyData;
class vtkTable;

class VTKCVTFILTERS_EXPORT vtkCVTFilter : public vtkDataObjectAlgorithm
{
public:
  ///@{
  /**
   * Standard methods for instantiation, type information, and printing.
   */
  static vtkCVTFilter* New();
  vtkTypeMacro(vtkCVTFilter, vtkDataObjectAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;
  ///@}

  /**
   * The optimization methods. The numbering is stable.
   */
  enum MethodType
  {
    LLOYD = 0,       ///< Lloyd's fixed-point iteration (sites <- centroids)
    LBFGS = 1,       ///< L-BFGS(LBFGSMemory), the default
    PLBFGS = 2,      ///< preconditioned L-BFGS (paper section 4.3)
    NEWTON = 3,      ///< Newton with a modified-Cholesky Hessian
    LLOYD_NEWTON = 4 ///< Lloyd, then Newton on X - T(X) (paper section 5.2)
  };

  ///@{
  /**
   * The optimization method (default LBFGS). PLBFGS and NEWTON need the
   * exact Hessian (planar and volume domains; not surfaces); LLOYD_NEWTON
   * may end with the stop reason "failure" (the loop of paper section 5.2).
   */
  vtkSetClampMacro(Method, int, LLOYD, LLOYD_NEWTON);
  vtkGetMacro(Method, int);
  void SetMethodToLloyd() { this->SetMethod(LLOYD); }
  void SetMethodToLBFGS() { this->SetMethod(LBFGS); }
  void SetMethodToPLBFGS() { this->SetMethod(PLBFGS); }
  void SetMethodToNewton() { this->SetMethod(NEWTON); }
  void SetMethodToLloydNewton() { this->SetMethod(LLOYD_NEWTON); }
  const char* GetMethodAsString();
  ///@}

  ///@{
  /**
   * Number of random initial sites (default 100), used when input 1 is not
   * connected. Must be >= 1; RequestData reports other values.
   */
  vtkSetMacro(NumberOfSites, vtkIdType);
  vtkGetMacro(NumberOfSites, vtkIdType);
  ///@}

  ///@{
  /**
   * Seed of the random initial sites (default 0). The same seed and input
   * give the same sites and the same result.
   */
  vtkSetMacro(RandomSeed, vtkTypeUInt64);
  vtkGetMacro(RandomSeed, vtkTypeUInt64);
  ///@}

  ///@{
  /**
   * Iteration budget of the optimizer (default 1000, the paper's setting).
   */
  vtkSetClampMacro(MaximumNumberOfIterations, int, 0, VTK_INT_MAX);
  vtkGetMacro(MaximumNumberOfIterations, int);
  ///@}

  ///@{
  /**
   * The optimizer stops when the Euclidean norm of the gradient of F over
   * all sites, |grad F|, is at most a bound set by this (default 1e-7, the
   * paper's setting) and ToleranceMode: in the default SCALED_TOLERANCE
   * mode the bound is GradientTolerance x (M L) / (M_0 L_0), the same
   * criterion whatever the units of length and of rho (see
   * ToleranceMode); in ABSOLUTE_TOLERANCE mode it is GradientTolerance
   * itself. EffectiveGradientTolerance holds the bound of the last update.
   */
  vtkSetClampMacro(GradientTolerance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(GradientTolerance, double);
  ///@}

  /**
   * How GradientTolerance and LloydNewtonSwitchTolerance are read. The
   * numbering is stable.
   */
  enum ToleranceModeType
  {
    ABSOLUTE_TOLERANCE = 0, ///< as given, in the domain's units
    SCALED_TOLERANCE = 1    ///< for the reference domain [-1,1]^d, rho = 1 (default)
  };

  ///@{
  /**
   * The stopping rule's units (default SCALED_TOLERANCE). |grad F| scales
   * like M L, with M = \int_Omega rho the total mass and L = |Omega|^(1/d)
   * the domain's size (d = 2, |Omega| the area, for a planar domain; d = 3,
   * the volume, for a volume): scaling the domain by s multiplies it by
   * s^(d+1), scaling rho by c multiplies it by c. An absolute bound thus
   * depends on the units: a country in square degrees starts near the
   * paper's 1e-7 and stops after a few iterations, a part in millimetres
   * never reaches it. Therefore, in SCALED_TOLERANCE mode the optimizer
   * stops at
   *   |grad F| <= GradientTolerance x (M L) / (M_0 L_0),
   * where M_0 L_0 = 2^(d+1) is the value of the paper's reference domain
   * [-1,1]^d with rho = 1 (M_0 = 2^d, L_0 = 2), and Lloyd-Newton switches
   * to Newton at 1/2 sum_i |x_i - c_i|^2 <= LloydNewtonSwitchTolerance x
   * (L / L_0)^2. On [-1,1]^d with rho = 1 both factors are exactly 1 (the
   * paper's criterion); elsewhere the same domain in other units, or with
   * rho times a constant, stops after the same iterations at the same
   * sites (up to the change of units and rounding; bit for bit under
   * powers of two). The rule does not scale with the
   * number of sites (neither does the paper's). For a constant rho, M is
   * rho |Omega|; otherwise it is the sum of the cell masses of one extra
   * energy evaluation at the initial sites. ABSOLUTE_TOLERANCE uses both
   * tolerances as given (the rule before this mode existed; e.g. the
   * paper's examples on other domains than [-1,1]^d, which used the
   * absolute 1e-7).
   */
  vtkSetClampMacro(ToleranceMode, int, ABSOLUTE_TOLERANCE, SCALED_TOLERANCE);
  vtkGetMacro(ToleranceMode, int);
  void SetToleranceModeToAbsolute() { this->SetToleranceMode(ABSOLUTE_TOLERANCE); }
  void SetToleranceModeToScaled() { this->SetToleranceMode(SCALED_TOLERANCE); }
  const char* GetToleranceModeAsString();
  ///@}

  /**
   * The bound on |grad F| that the optimizer of the last (or the running)
   * update stops at, in the domain's units: GradientTolerance times the
   * factor of ToleranceMode (0 before an update, or when it failed before
   * the optimizer started). Also in the field data, as
   * EffectiveGradientTolerance.
   */
  vtkGetMacro(EffectiveGradientTolerance, double);

  ///@{
  /**
   * Number M of correction pairs kept by L-BFGS (default 7).
   */
  vtkSetClampMacro(LBFGSMemory, int, 1, VTK_INT_MAX);
  vtkGetMacro(LBFGSMemory, int);
  ///@}

  ///@{
  /**
   * T of P-L-BFGS(M, T): the exact Hessian is assembled and factored every
   * T iterations and its solve serves as L-BFGS's initial inverse Hessian
   * in between (default 20, the paper's choice; 0 means every iteration).
   * Used by the PLBFGS method only.
   */
  vtkSetClampMacro(HessianUpdatePeriod, int, 0, VTK_INT_MAX);
  vtkGetMacro(HessianUpdatePeriod, int);
  ///@}

  ///@{
  /**
   * Epsilon of Lloyd-Newton: Lloyd iterations run until
   * 1/2 sum_i |x_i - c_i|^2 (paper eq. 6) is at most this (times
   * (L / L_0)^2 in SCALED_TOLERANCE mode, see ToleranceMode), then
   * Newton's root finding takes over (default 1e-6). Must be > 0;
   * RequestData reports other values. Used by the LLOYD_NEWTON method only.
   */
  vtkSetClampMacro(LloydNewtonSwitchTolerance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(LloydNewtonSwitchTolerance, double);
  ///@}

  ///@{
  /**
   * Whether to test the result for stability (default on): the smallest
   * eigenvalue of the Hessian at the returned sites goes to the field data
   * SmallestHessianEigenvalue, and IsStable is 1 when it is positive beyond
   * 1e-8 times the largest diagonal entry (a local minimum of F, a stable
   * CVT), else 0 (a saddle, or zero to that precision). Costs one Hessian
   * evaluation and a sparse factorisation plus a Lanczos iteration (dense
   * eigenvalues up to 800 unknowns); turn off for very large problems.
   * Domains without a Hessian get neither array.
   */
  vtkSetMacro(ComputeStability, vtkTypeBool);
  vtkGetMacro(ComputeStability, vtkTypeBool);
  vtkBooleanMacro(ComputeStability, vtkTypeBool);
  ///@}

  ///@{
  /**
   * The density rho, evaluated at points of the domain's plane, or in
   * space for a volume domain (default none: rho = 1, unless
   * DensityArrayName is set). Values must be finite and > 0 on the domain.
   * Cell integrals use a degree-5 quadrature, 7 points per triangle (4^s
   * parts after DensitySubdivisions = s splits) in the plane, 14 per
   * tetrahedron (8^s parts) in a volume. Evaluated from one thread
   * (implicit functions may cache state).
   */
  virtual void SetDensityFunction(vtkImplicitFunction*);
  vtkGetObjectMacro(DensityFunction, vtkImplicitFunction);
  ///@}

  ///@{
  /**
   * Subdivisions of each quadrature triangle or tetrahedron for
   * DensityFunction, in [0, 6] (default 0; in a volume each level costs 8
   * times more).
   */
  vtkSetClampMacro(DensitySubdivisions, int, 0, 6);
  vtkGetMacro(DensitySubdivisions, int);
  ///@}

  ///@{
  /**
   * How a planar domain's loops that cross themselves or each other, share
   * an edge or touch an edge at a vertex are read (default off: refused
   * with an error naming the edges). On: as the boundary of their even-odd
   * region, the rule GIS tools apply to invalid rings (a point is inside
   * when a ray from it crosses the loops an odd number of times; crossings
   * become vertices, an edge given twice bounds nothing), with a warning
   * saying what changed. Meant for maps whose rounded coordinates made
   * islands share a coast or a coast cross itself; a ring that crosses the
   * antimeridian in longitude and latitude is still a different region
   * than the one meant. Valid loops are read the same either way. A density
   * array cannot be placed on the vertices made at crossings (an error).
   */
  vtkSetMacro(RepairLoops, vtkTypeBool);
  vtkGetMacro(RepairLoops, vtkTypeBool);
  vtkBooleanMacro(RepairLoops, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Name of a one-component point array on the domain giving rho at the
   * domain's vertices, linear in between (on each triangle of a triangle
   * mesh input; on the domain's own triangulation of its loop vertices for
   * polygon input; on each tetrahedron of a tetrahedral mesh). A closed
   * surface cannot carry it (values on the boundary do not say what rho is
   * inside): that is an error. Default none. Values must be finite and > 0.
   * Setting both this and DensityFunction is an error.
   */
  vtkSetStringMacro(DensityArrayName);
  vtkGetStringMacro(DensityArrayName);
  ///@}

  ///@{
  /**
   * Connect the optional initial sites (input port 1).
   */
  void SetInitialSitesConnection(vtkAlgorithmOutput* output);
  void SetInitialSitesData(vtkDataObject* sites);
  ///@}

  ///@{
  /**
   * The outputs by role (see the class description).
   */
  vtkPolyData* GetSitesOutput();
  vtkTable* GetHistoryOutput();
  ///@}

  ///@{
  /**
   * The latest iteration of the running optimization: its number, F and
   * |grad F| (iteration 0 is the initial sites; -1 before it, e.g. in the
   * executive's first ProgressEvent). Meant for ProgressEvent observers (a
   * progress bar printing F); after an update they hold the last
   * iteration. The same is in the ProgressText.
   */
  vtkGetMacro(CurrentIteration, int);
  vtkGetMacro(CurrentEnergy, double);
  vtkGetMacro(CurrentGradientNorm, double);
  ///@}

  /**
   * Includes the DensityFunction's modification time.
   */
  vtkMTimeType GetMTime() override;

protected:
  vtkCVTFilter();
  ~vtkCVTFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  int Method;
  vtkIdType NumberOfSites;
  vtkTypeUInt64 RandomSeed;
  int MaximumNumberOfIterations;
  double GradientTolerance;
  int ToleranceMode;
  int LBFGSMemory;
  int HessianUpdatePeriod;
  double LloydNewtonSwitchTolerance;
  vtkTypeBool ComputeStability;
  vtkImplicitFunction* DensityFunction;
  int DensitySubdivisions;
  vtkTypeBool RepairLoops;
  char* DensityArrayName;

  int CurrentIteration;
  double CurrentEnergy;
  double CurrentGradientNorm;
  double EffectiveGradientTolerance;

private:
  vtkCVTFilter(const vtkCVTFilter&) = delete;
  void operator=(const vtkCVTFilter&) = delete;
};

#endif
