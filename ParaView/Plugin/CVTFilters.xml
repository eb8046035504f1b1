<ServerManagerConfiguration>
  <!-- vtkCVT's filters for ParaView. Every property of the VTK classes is
       exposed; the defaults are the VTK classes' own (vtkCVTFilter.h,
       vtkCCVTRemesher.h). -->
  <ProxyGroup name="filters">
    <!-- ================================================================ -->
    <SourceProxy name="CVTTessellation"
                 class="vtkPVCVTFilter"
                 label="CVT Tessellation">
      <Documentation
        long_help="Centroidal Voronoi tessellation of a planar domain, by L-BFGS (Liu, Wang, Levy et al. 2009) or Lloyd's method."
        short_help="Centroidal Voronoi tessellation (CVT) of a planar domain.">
        Computes a centroidal Voronoi tessellation (CVT): sites x_1..x_n in
        the domain, each the centroid (for the density rho) of its Voronoi
        cell restricted to the domain. A CVT is a critical point of the
        energy F(X) = sum_i integral over cell i of rho(x)|x - x_i|^2, whose
        gradient is dF/dx_i = 2 m_i (x_i - c_i). The input is a polygonal
        domain in one plane (polygons or closed polylines; a loop inside
        another is a hole), or a triangle mesh in one plane. Outputs: the
        cells (SiteId, Mass, Centroid, Energy per cell; final Energy,
        GradientNorm, Iterations, StopReason as field data), the sites (Mass,
        Gradient) and the convergence history (a table: Iteration, Energy,
        GradientNorm, Evaluations, Seconds; show it in a Line Chart View with
        Iteration or Seconds as the X array).
      </Documentation>
      <InputProperty name="Input"
                     command="SetInputConnection"
                     port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
          <DataType value="vtkUnstructuredGrid" />
          <DataType value="vtkImageData" />
          <DataType value="vtkRectilinearGrid" />
          <DataType value="vtkStructuredGrid" />
        </DataTypeDomain>
        <InputArrayDomain name="density_arrays"
                          attribute_type="point"
                          number_of_components="1"
                          optional="1" />
        <Documentation>
          The domain: polygons or closed polyline loops lying in one plane
          (any plane), or a planar triangle mesh (a 2D CVT, cells as
          polygons); or a closed triangle surface or a tetrahedral mesh
          (a 3D CVT, cells as polyhedra in an unstructured grid); or an
          image or structured grid, read as the mesh of its cells: one
          layer of pixels is planar, voxels a volume, and its point scalars
          can be the density.
        </Documentation>
      </InputProperty>
      <InputProperty name="InitialSites"
                     label="Initial Sites"
                     command="SetInputConnection"
                     port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          Optional initial sites: the points of any point set, in the
          domain's plane and inside the domain. Without them, Number Of Sites
          random sites are drawn with probability proportional to rho.
        </Documentation>
      </InputProperty>

      <IntVectorProperty name="Method"
                         command="SetMethod"
                         number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Lloyd" />
          <Entry value="1" text="L-BFGS" />
          <Entry value="2" text="P-L-BFGS" />
          <Entry value="3" text="Newton" />
          <Entry value="4" text="Lloyd-Newton" />
        </EnumerationDomain>
        <Documentation>
          The optimization method: Lloyd's fixed-point iteration (sites
          move to their cell centroids), L-BFGS (the default, quasi-Newton
          with L-BFGS Memory correction pairs), preconditioned L-BFGS
          (P-L-BFGS(M, T), with the exact Hessian every Hessian Update Period
          iterations), Newton with a modified-Cholesky Hessian, or Lloyd then
          Newton (may stop with "failure", the loop of the paper's section
          5.2).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfSites"
                         label="Number Of Sites"
                         command="SetNumberOfSites"
                         number_of_elements="1"
                         default_values="100">
        <IntRangeDomain name="range" min="1" max="100000" />
        <Documentation>
          Number of random initial sites, used when Initial Sites is not
          connected (at least 1; the slider's upper end is no limit).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RandomSeed"
                         label="Random Seed"
                         command="SetSeed"
                         number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" />
        <Documentation>
          Seed of the random initial sites: the same seed and input give the
          same sites and the same result.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumNumberOfIterations"
                         label="Maximum Number Of Iterations"
                         command="SetMaximumNumberOfIterations"
                         number_of_elements="1"
                         default_values="1000">
        <IntRangeDomain name="range" min="0" max="10000" />
        <Documentation>
          Iteration budget of the optimizer (the paper uses 1000).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GradientTolerance"
                            label="Gradient Tolerance"
                            command="SetGradientTolerance"
                            number_of_elements="1"
                            default_values="1e-7">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          The optimizer stops when the Euclidean norm of the gradient of F
          over all sites is at most a bound set by this (the paper uses 1e-7)
          and Tolerance Mode.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ToleranceMode"
                         label="Tolerance Mode"
                         command="SetToleranceMode"
                         number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Absolute" />
          <Entry value="1" text="Scaled" />
        </EnumerationDomain>
        <Documentation>
          Scaled (the default): stop at |grad F| &lt;= Gradient Tolerance x
          (M L) / (M_0 L_0), with M the integral of rho over the domain, L =
          |Omega|^(1/d) and M_0 L_0 = 2^(d+1) the value of [-1,1]^d with
          rho = 1: the same criterion in any units of length or density,
          and exactly the paper's on [-1,1]^d (the Lloyd-Newton switch
          tolerance is scaled by (L / 2)^2). Absolute: stop at |grad F| &lt;=
          Gradient Tolerance, in the domain's units.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="LBFGSMemory"
                         label="L-BFGS Memory"
                         command="SetLBFGSMemory"
                         number_of_elements="1"
                         default_values="7">
        <IntRangeDomain name="range" min="1" max="200" />
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="or">
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Method" value="1" />
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Method" value="2" />
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
        <Documentation>
          Number M of correction pairs kept by L-BFGS (the paper compares 7
          and 20).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="HessianUpdatePeriod"
                         label="Hessian Update Period"
                         command="SetHessianUpdatePeriod"
                         number_of_elements="1"
                         default_values="20">
        <IntRangeDomain name="range" min="0" max="200" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="Method" value="2" />
        </Hints>
        <Documentation>
          T of P-L-BFGS(M, T): the exact Hessian is assembled and factored
          every T iterations (0: every iteration) and its solve is L-BFGS's
          initial inverse Hessian in between (the paper uses 20).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LloydNewtonSwitchTolerance"
                            label="Lloyd-Newton Switch Tolerance"
                            command="SetLloydNewtonSwitchTolerance"
                            number_of_elements="1"
                            default_values="1e-6">
        <DoubleRangeDomain name="range" min="0" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="Method" value="4" />
        </Hints>
        <Documentation>
          Epsilon of Lloyd-Newton: Lloyd iterations run until 1/2 sum_i
          |x_i - c_i|^2 (sites to their centroids) is at most this (times
          (L / 2)^2 in the Scaled tolerance mode), then Newton's root
          finding takes over. Must be positive.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="RepairLoops"
                         label="Repair Loops"
                         command="SetRepairLoops"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Planar domains: read loops that cross themselves or each other,
          share an edge or touch an edge at a vertex as the boundary of
          their even-odd region (the rule GIS tools apply to invalid rings),
          with a warning, instead of refusing them.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeStability"
                         label="Compute Stability"
                         command="SetComputeStability"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Test the result for stability: the smallest eigenvalue of the
          Hessian at the final sites goes to the field data
          SmallestHessianEigenvalue, and IsStable is 1 for a local minimum
          of F (a stable CVT). Costs one Hessian and a sparse factorisation;
          turn off for very large problems.
        </Documentation>
      </IntVectorProperty>

      <StringVectorProperty name="DensityArrayName"
                            label="Density Array"
                            command="SetDensityArrayName"
                            number_of_elements="1"
                            default_values="None">
        <ArrayListDomain name="array_list"
                         input_domain_name="density_arrays"
                         none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          A one-component point array on the domain giving the density rho
          at its vertices, linear in between; values must be finite and
          positive. None: rho comes from Density Function, or is 1.
        </Documentation>
      </StringVectorProperty>
      <ProxyProperty name="DensityFunction"
                     label="Density Function"
                     command="SetDensityFunction">
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="None" />
          <Proxy group="implicit_functions" name="Quadric" />
          <Proxy group="implicit_functions" name="Plane" />
          <Proxy group="implicit_functions" name="Sphere" />
          <Proxy group="implicit_functions" name="Box" />
          <Proxy group="implicit_functions" name="Cylinder" />
        </ProxyListDomain>
        <Documentation>
          An implicit function evaluated as the density rho(x); it must be
          finite and positive on the domain, e.g. a Quadric a0 x^2 + a1 y^2
          + ... + a9 with a9 > 0, or a Plane whose positive side contains the
          domain. None: rho comes from Density Array, or is 1. Setting both a
          function and an array is an error.
        </Documentation>
      </ProxyProperty>
      <IntVectorProperty name="DensitySubdivisions"
                         label="Density Subdivisions"
                         command="SetDensitySubdivisions"
                         number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" max="6" />
        <Documentation>
          With a Density Function, cell integrals use a degree-5 triangle
          quadrature with each triangle split this many times (4^s parts),
          for densities that vary quickly.
        </Documentation>
      </IntVectorProperty>

      <OutputPort index="0" name="Cells" />
      <OutputPort index="1" name="Sites" />
      <OutputPort index="2" name="History" />
      <Hints>
        <ShowInMenu category="vtkCVT" />
        <View type="XYChartView" port="2" />
      </Hints>
    </SourceProxy>
    <!-- ================================================================ -->
    <SourceProxy name="CVTRemesh"
                 class="vtkPVCCVTRemesher"
                 label="CVT Remesh">
      <Documentation
        long_help="Isotropic remeshing of a triangle surface by constrained centroidal Voronoi tessellation (Liu, Wang, Levy et al. 2009, section 6)."
        short_help="Isotropic surface remeshing by constrained CVT.">
        Turns a triangle surface (closed or with boundary, any genus) into
        an isotropic, well-shaped triangle mesh with a chosen number of
        vertices: the restricted Delaunay triangulation of a constrained
        centroidal Voronoi tessellation of the surface. The sites minimise
        the CVT energy over their cells restricted to the surface, with the
        gradient projected on the tangent plane, by L-BFGS or Lloyd's
        method. Boundary loops keep sites, so holes survive; vertices with a
        large angle defect (spikes, corners) keep a fixed site. Outputs: the
        remesh (point data Mass; field data Energy, GradientNorm,
        Iterations, StopReason, MeshReport), the restricted Voronoi cells
        (SiteId, Mass, Centroid, Energy) and the convergence history (a
        table for a Line Chart View).
      </Documentation>
      <InputProperty name="Input"
                     command="SetInputConnection"
                     port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <InputArrayDomain name="density_arrays"
                          attribute_type="point"
                          number_of_components="1"
                          optional="1" />
        <Documentation>
          The surface: polygons (triangulated) or triangle strips; manifold,
          without zero-area triangles.
        </Documentation>
      </InputProperty>
      <InputProperty name="InitialSites"
                     label="Initial Sites"
                     command="SetInputConnection"
                     port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          Optional initial sites, projected on the surface. Without them,
          Number Of Sites random sites (by area and rho), or the input's
          vertices with Use Input Vertices As Sites.
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="Method"
                         command="SetMethod"
                         number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Lloyd" />
          <Entry value="1" text="L-BFGS" />
        </EnumerationDomain>
        <Documentation>
          The optimization method: Lloyd's iteration (sites move to their
          constrained centroids) or L-BFGS (the default).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfSites"
                         label="Number Of Sites"
                         command="SetNumberOfSites"
                         number_of_elements="1"
                         default_values="1000">
        <IntRangeDomain name="range" min="1" max="100000" />
        <Documentation>
          Number of vertices of the remesh (at least 1, leaving room for 3
          sites per boundary loop and one per corner).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseInputVerticesAsSites"
                         label="Use Input Vertices As Sites"
                         command="SetUseInputVerticesAsSites"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Start from the input's vertices instead of random sites: the
          remesh has as many vertices as the input (paper section 6.3).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RandomSeed"
                         label="Random Seed"
                         command="SetSeed"
                         number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" />
        <Documentation>
          Seed of the random initial sites: the same seed and input give the
          same remesh.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumNumberOfIterations"
                         label="Maximum Number Of Iterations"
                         command="SetMaximumNumberOfIterations"
                         number_of_elements="1"
                         default_values="100">
        <IntRangeDomain name="range" min="0" max="10000" />
        <Documentation>
          Iteration budget (remeshing needs a good CVT, not one converged to
          rounding).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GradientTolerance"
                            label="Gradient Tolerance"
                            command="SetGradientTolerance"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Stop when the constrained gradient norm is at most
          max(Gradient Tolerance, Relative Gradient Tolerance x its initial
          norm).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RelativeGradientTolerance"
                            label="Relative Gradient Tolerance"
                            command="SetRelativeGradientTolerance"
                            number_of_elements="1"
                            default_values="1e-3">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          The stopping bound relative to the initial gradient norm (see
          Gradient Tolerance).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="LBFGSMemory"
                         label="L-BFGS Memory"
                         command="SetLBFGSMemory"
                         number_of_elements="1"
                         default_values="7">
        <IntRangeDomain name="range" min="1" max="200" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="Method" value="1" />
        </Hints>
        <Documentation>
          Number M of correction pairs kept by L-BFGS.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="DensityArrayName"
                            label="Density Array"
                            command="SetDensityArrayName"
                            number_of_elements="1"
                            default_values="None">
        <ArrayListDomain name="array_list"
                         input_domain_name="density_arrays"
                         none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          A one-component point array of the input giving the density rho
          at the vertices, linear on each triangle; sites gather where rho
          is large (cell size ~ rho^(-1/4)). None: rho = 1.
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="CornerAngle"
                            label="Corner Angle"
                            command="SetCornerAngle"
                            number_of_elements="1"
                            default_values="45">
        <DoubleRangeDomain name="range" min="0" max="360" />
        <Documentation>
          Input vertices whose angle defect is at least this many degrees
          keep a fixed site, so that spikes and corners survive (0: none, the
          paper's plain constrained CVT).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FeatureAngle"
                            label="Feature Angle"
                            command="SetFeatureAngle"
                            number_of_elements="1"
                            default_values="45">
        <DoubleRangeDomain name="range" min="0" max="180" />
        <Documentation>
          Interior edges where the normals of the two triangles differ by more
          than this many degrees are creases that the remesh keeps as edges,
          with fixed sites where creases meet or end (0: none).
        </Documentation>
      </DoubleVectorProperty>
      <OutputPort index="0" name="Remesh" />
      <OutputPort index="1" name="Cells" />
      <OutputPort index="2" name="History" />
      <Hints>
        <ShowInMenu category="vtkCVT" />
        <View type="XYChartView" port="2" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
