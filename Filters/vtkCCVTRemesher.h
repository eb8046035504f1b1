/**
 * @class   vtkCCVTRemesher
 * @brief   isotropic remeshing of a triangle surface by constrained CVT
 *
 * vtkCCVTRemesher turns a triangle surface (closed or with boundary, any
 * genus) into an isotropic, well-shaped triangle mesh with a chosen number
 * of vertices: the dual (restricted Delaunay triangulation) of a constrained
 * centroidal Voronoi tessellation of the surface (Du, Gunzburger and Ju
 * 2003's CCVT with the Euclidean metric, computed as in Liu, Wang, Levy et
 * al. 2009, section 6). The sites minimise F(X) = sum_i \int_{Omega_i} rho
 * |x - x_i|^2 over their cells restricted to the surface (computed exactly
 * by splitting the mesh triangles), with the gradient projected on the
 * tangent plane and the sites projected back on the surface after each
 * step, by L-BFGS (default) or Lloyd's method. The mathematics lives in the
 * VTK-free vtkCVT Core (cvt::remeshSurface); this class only converts.
 *
 * On a surface with boundary some sites move along the boundary loops, so
 * the remesh keeps every hole; vertices where the input concentrates
 * curvature (spikes, cone points, boundary corners: an angle defect of at
 * least CornerAngle) keep a site each. Sharp creases are kept as mesh
 * edges: interior edges whose two triangles' normals differ by more than
 * FeatureAngle (as vtkFeatureEdges' FeatureAngle) form feature lines; their
 * junctions and ends keep a fixed site each, and sites on a line move only
 * along it, so that no triangle of the remesh cuts across a crease.
 *
 * Input 0 (required): a vtkPolyData surface. Polygons are triangulated and
 * triangle strips split; vertices and lines are ignored (an input with no
 * polygons is an error). Identical points are merged, degenerate and
 * duplicate triangles skipped, orientation made consistent (each component
 * keeps its majority orientation), non-manifold vertices (pinch points) split
 * into one vertex per fan, zero-area triangles with three collinear vertices
 * absorbed by their neighbour, all said in a warning; non-manifold edges and
 * non-finite coordinates are errors.
 * Input 1 (optional): initial sites, any vtkPointSet; its points are
 * projected on the surface. Without it, NumberOfSites sites are drawn with
 * probability proportional to area x rho from RandomSeed, or the input's
 * vertices are used (UseInputVerticesAsSites).
 *
 * Outputs:
 *  - 0, the remesh: vtkPolyData of triangles on the sites, oriented like
 *    the input. Point data: Mass (\int rho over the site's cell). Field
 *    data: Energy, GradientNorm, Iterations, Evaluations, StopReason,
 *    StopMessage, Optimizer (as vtkCVTFilter), MeshReport (a string:
 *    triangles, boundary loops, and any defect of the dual mesh),
 *    FeatureLines and FixedSites (the feature lines found and the sites
 *    fixed at corners and at their junctions and ends).
 *  - 1, the restricted Voronoi cells: vtkPolyData, one polygon per piece of
 *    a cell on a mesh triangle. Cell data: SiteId, Mass, Centroid (3
 *    components, in space), Energy.
 *  - 2, the convergence history: vtkTable with one row per iteration
 *    (row 0 is the initial sites): Iteration, Energy, GradientNorm,
 *    Evaluations, Seconds, as vtkCVTFilter's.
 *
 * Progress is reported every iteration and AbortExecute is honoured (the
 * outputs then describe the sites reached). Bad input or parameters give a
 * vtkErrorMacro naming the problem, empty outputs and a failed update.
 *
 * @sa
 * vtkCVTFilter
 */

#ifndef vtkCCVTRemesher_h
#define vtkCCVTRemesher_h

#include "vtkCVTFiltersModule.h" // For export macro
#include "vtkPolyDataAlgorithm.h"

class vtkTable;

class VTKCVTFILTERS_EXPORT vtkCCVTRemesher : public vtkPolyDataAlgorithm
{
public:
  ///@{
  /**
   * Standard methods for instantiation, type information, and printing.
   */
  static vtkCCVTRemesher* New();
  vtkTypeMacro(vtkCCVTRemesher, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;
  ///@}

  /**
   * The optimization methods (numbered as in vtkCVTFilter).
   */
  enum MethodType
  {
    LLOYD = 0, ///< Lloyd's iteration (sites <- constrained centroids)
    LBFGS = 1  ///< L-BFGS(LBFGSMemory), the default
  };

  ///@{
  /**
   * The optimization method (default LBFGS).
   */
  vtkSetClampMacro(Method, int, LLOYD, LBFGS);
  vtkGetMacro(Method, int);
  void SetMethodToLloyd() { this->SetMethod(LLOYD); }
  void SetMethodToLBFGS() { this->SetMethod(LBFGS); }
  const char* GetMethodAsString();
  ///@}

  ///@{
  /**
   * Number of vertices of the remesh (default 1000), when neither input 1
   * nor UseInputVerticesAsSites gives the sites. Must be >= 1 and leave
   * room for 3 sites per boundary loop and one per corner.
   */
  vtkSetMacro(NumberOfSites, vtkIdType);
  vtkGetMacro(NumberOfSites, vtkIdType);
  ///@}

  ///@{
  /**
   * Start from the input's (merged) vertices instead of random sites
   * (default off): the remesh then has as many vertices as the input, as
   * in the paper's section 6.3.
   */
  vtkSetMacro(UseInputVerticesAsSites, vtkTypeBool);
  vtkGetMacro(UseInputVerticesAsSites, vtkTypeBool);
  vtkBooleanMacro(UseInputVerticesAsSites, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Seed of the random initial sites (default 0): the same seed and input
   * give the same remesh.
   */
  vtkSetMacro(RandomSeed, vtkTypeUInt64);
  vtkGetMacro(RandomSeed, vtkTypeUInt64);
  ///@}

  ///@{
  /**
   * Iteration budget (default 100: remeshing needs a good CVT, not a
   * converged one to rounding).
   */
  vtkSetClampMacro(MaximumNumberOfIterations, int, 0, VTK_INT_MAX);
  vtkGetMacro(MaximumNumberOfIterations, int);
  ///@}

  ///@{
  /**
   * The optimizer stops when the norm of the constrained gradient of F over
   * all sites is at most max(GradientTolerance, RelativeGradientTolerance x
   * its initial norm). Defaults 0 (absolute) and 1e-3 (relative).
   */
  vtkSetClampMacro(GradientTolerance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(GradientTolerance, double);
  vtkSetClampMacro(RelativeGradientTolerance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(RelativeGradientTolerance, double);
  ///@}

  ///@{
  /**
   * Number M of correction pairs kept by L-BFGS (default 7).
   */
  vtkSetClampMacro(LBFGSMemory, int, 1, VTK_INT_MAX);
  vtkGetMacro(LBFGSMemory, int);
  ///@}

  ///@{
  /**
   * Name of a one-component point array of the input giving the density
   * rho at the vertices, linear on each triangle (default none: rho = 1).
   * Sites gather where rho is large (cell size ~ rho^(-1/4)). Values must be
   * finite and > 0.
   */
  vtkSetStringMacro(DensityArrayName);
  vtkGetStringMacro(DensityArrayName);
  ///@}

  ///@{
  /**
   * Input vertices whose angle defect (2 pi minus the sum of the angles
   * around them; pi minus it on the boundary) is at least this many
   * degrees keep a fixed site, so that spikes and corners survive (default
   * 45; 0 turns it off: the paper's plain constrained CVT).
   */
  vtkSetClampMacro(CornerAngle, double, 0.0, 360.0);
  vtkGetMacro(CornerAngle, double);
  ///@}

  ///@{
  /**
   * Interior edges where the normals of the two triangles differ by more
   * than this many degrees (90 at a cube's edges; vtkFeatureEdges'
   * FeatureAngle) are feature lines that the remesh keeps as edges (default
   * 45; 0 turns feature lines off). A value outside [0, 180] is an error at
   * the update.
   */
  vtkSetMacro(FeatureAngle, double);
  vtkGetMacro(FeatureAngle, double);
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
  vtkPolyData* GetCellsOutput();
  vtkTable* GetHistoryOutput();
  ///@}

  ///@{
  /**
   * The latest iteration of the running optimization: its number, F and
   * the constrained |grad F| (-1 before the first iteration), for
   * ProgressEvent observers such as a progress bar; after an update they
   * hold the last iteration. As vtkCVTFilter's; the same is in the
   * ProgressText.
   */
  vtkGetMacro(CurrentIteration, int);
  vtkGetMacro(CurrentEnergy, double);
  vtkGetMacro(CurrentGradientNorm, double);
  ///@}

protected:
  vtkCCVTRemesher();
  ~vtkCCVTRemesher() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  int Method;
  vtkIdType NumberOfSites;
  vtkTypeBool UseInputVerticesAsSites;
  vtkTypeUInt64 RandomSeed;
  int MaximumNumberOfIterations;
  double GradientTolerance;
  double RelativeGradientTolerance;
  int LBFGSMemory;
  char* DensityArrayName;
  double CornerAngle;
  double FeatureAngle;

  int CurrentIteration;
  double CurrentEnergy;
  double CurrentGradientNorm;

private:
  vtkCCVTRemesher(const vtkCCVTRemesher&) = delete;
  void operator=(const vtkCCVTRemesher&) = delete;
};

#endif
