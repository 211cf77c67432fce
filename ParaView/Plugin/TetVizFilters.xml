<ServerManagerConfiguration>
  <!-- TetViz filters (thesis chapters 2-4). In paraview.simple each proxy is
       a function of its label without spaces: TetVizTetrahedralize(...),
       TetVizIntervalTreeContour(...), ... Property names are the VTK
       classes' setters (TetsPerHex = SetTetsPerHex), or ParaView's own name
       where ParaView has the concept (Isosurfaces, ContourBy). -->
  <ProxyGroup name="filters">

    <!-- ============================================================ tvTetrahedralize -->
    <SourceProxy name="TetVizTetrahedralize" class="tvTetrahedralize" label="TetViz Tetrahedralize" executive="tvPVQuietExecutive">
      <Documentation long_help="Splits every cell of a dataset into tetrahedra."
                     short_help="Any dataset to a tetrahedral complex.">
        Every dataset becomes a conforming tetrahedral complex: hexahedra of
        image data and curvilinear grids into 5 or 6 tetrahedra (TetsPerHex),
        other cells by VTK's triangulation. Point data is kept; the grid index
        of every point (tvGridIndex) is added for structured input.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkDataSet"/></DataTypeDomain>
        <Documentation>The dataset to tetrahedralize.</Documentation>
      </InputProperty>
      <IntVectorProperty name="TetsPerHex" command="SetTetsPerHex" number_of_elements="1" default_values="6">
        <EnumerationDomain name="enum"><Entry value="5" text="5"/><Entry value="6" text="6"/></EnumerationDomain>
        <Documentation>Tetrahedra per hexahedron: 6 (the thesis's split, default) or 5 (alternating).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GenerateGridIndex" command="SetGenerateGridIndex" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Store the grid index of every point (tvGridIndex) for structured input (used by the lifting).</Documentation>
      </IntVectorProperty>
      <Hints><ShowInMenu category="TetViz"/></Hints>
    </SourceProxy>

    <!-- ============================================================ tvMeshQuality -->
    <SourceProxy name="TetVizMeshQuality" class="tvMeshQuality" label="TetViz Mesh Quality" executive="tvPVQuietExecutive">
      <Documentation long_help="Validates a tetrahedral complex and optionally repairs it."
                     short_help="Validate and repair a tetrahedral mesh.">
        Checks a tetrahedral complex (orientation, zero-volume cells, duplicated
        points, conformity) and reports per-cell quality; with Repair on,
        negatively oriented tetrahedra are flipped, and with DropZeroVolume on
        zero-volume tetrahedra are removed.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkUnstructuredGrid"/></DataTypeDomain>
        <Documentation>A tetrahedral unstructured grid.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Repair" command="SetRepair" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Repair what can be repaired (orientation).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="DropZeroVolume" command="SetDropZeroVolume" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Remove the zero-volume tetrahedra.</Documentation>
      </IntVectorProperty>
      <Hints><ShowInMenu category="TetViz"/></Hints>
    </SourceProxy>

    <!-- ============================================================ tvTetGenMesh -->
    <SourceProxy name="TetVizTetGenMesh" class="tvTetGenMesh" label="TetViz TetGen Mesh" executive="tvPVQuietExecutive">
      <Documentation long_help="Constrained Delaunay tetrahedralization of a closed surface (TetGen)."
                     short_help="Mesh a closed surface with TetGen.">
        Meshes the inside of a closed, non-self-intersecting triangulated
        surface with TetGen (quality bound RadiusEdgeRatio, volume bound
        MaxVolume); the optional Source supplies scattered points whose point
        data is interpolated to the mesh.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkPolyData"/></DataTypeDomain>
        <Documentation>The closed triangulated surface.</Documentation>
      </InputProperty>
      <InputProperty name="Source" command="SetSourceConnection" port_index="1">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkDataSet"/></DataTypeDomain>
        <Hints><Optional/></Hints>
        <Documentation>Optional scattered points (with point data) to mesh with the surface.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="RadiusEdgeRatio" command="SetRadiusEdgeRatio" number_of_elements="1" default_values="2.0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Quality bound (circumradius over shortest edge); 0 = no quality refinement.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxVolume" command="SetMaxVolume" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Largest tetrahedron volume; 0 = unbounded.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MergeTolerance" command="SetMergeTolerance" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Points closer than this are merged before meshing.</Documentation>
      </DoubleVectorProperty>
      <Hints><ShowInMenu category="TetViz"/></Hints>
    </SourceProxy>

    <!-- ============================================================ tvIntervalTreeContour -->
    <SourceProxy name="TetVizIntervalTreeContour" class="tvIntervalTreeContour" label="TetViz Interval Tree Contour" executive="tvPVQuietExecutive">
      <Documentation long_help="Isosurfaces of a tetrahedral complex: interval tree + marching tetrahedra (thesis 2.2)."
                     short_help="Isosurfaces on tetrahedra.">
        The active tetrahedra of each isovalue come from an interval tree and
        are cut by marching tetrahedra: no zero-area triangles, consistently
        oriented, shared vertices, normals from the vertex gradients. Any
        non-tetrahedral input is tetrahedralized first (TetsPerHex) with a
        warning. Changing only the isovalues reuses the tree. Cell arrays
        tvSourceCell and tvContourIndex say where each triangle came from.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkDataSet"/></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>A tetrahedral complex (or any dataset) with point scalars.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Contour By" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" number_of_elements="5" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array to contour.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="ContourValues" label="Isosurfaces" command="SetValue"
                            number_of_elements="0" number_of_elements_per_command="1" repeat_command="1"
                            set_number_command="SetNumberOfContours" use_index="1" animateable="1">
        <ArrayRangeDomain name="scalar_range">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
            <Property name="SelectInputScalars" function="ArraySelection"/>
          </RequiredProperties>
        </ArrayRangeDomain>
        <Documentation>The isovalues.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ComputeNormals" command="SetComputeNormals" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Point normals (how: Normal Mode).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NormalMode" command="SetNormalMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Vertex Gradients"/>
          <Entry value="1" text="Triangle Average"/>
        </EnumerationDomain>
        <Documentation>Vertex Gradients: the solid-angle-weighted vertex gradients interpolated along the edge
          (thesis 2.2.2; smooth). Triangle Average: VTK's Contour3DLinearGrid normals, the mean of the unit
          normals of the triangles around each point (no gradients; cheaper on a first request).</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ComputeNormals" value="1"/></Hints>
      </IntVectorProperty>
      <IntVectorProperty name="InterpolateAttributes" command="SetInterpolateAttributes" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Interpolate every input point array onto the isosurface.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseIntervalTree" command="SetUseIntervalTree" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Search the active cells with the interval tree (off: visit every cell).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseAdjacency" command="SetUseAdjacency" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Use the face adjacency so a facet on a mesh face is produced once.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ShortestDiagonal" command="SetShortestDiagonal" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Split the quadrilaterals of marching tetrahedra along their shortest diagonal.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TetsPerHex" command="SetTetsPerHex" number_of_elements="1" default_values="6" panel_visibility="advanced">
        <EnumerationDomain name="enum"><Entry value="5" text="5"/><Entry value="6" text="6"/></EnumerationDomain>
        <Documentation>Tetrahedra per hexahedron when the input must be tetrahedralized first.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Isosurfaces"><Property name="ContourValues"/></PropertyGroup>
      <Hints>
        <Visibility replace_input="2"/>
        <ShowInMenu category="TetViz"/>
      </Hints>
    </SourceProxy>

    <!-- ============================================================ tvTetraSplit -->
    <SourceProxy name="TetVizTetraSplit" class="tvTetraSplit" label="TetViz Tetra Split" executive="tvPVQuietExecutive">
      <Documentation long_help="Splits the tetrahedra along isosurfaces: the explicitly split mesh (thesis chapter 4)."
                     short_help="Split tetrahedra along isosurfaces.">
        Every tetrahedron crossed by the isovalues is cut into its blocks and
        every block into tetrahedra from the thesis's tables (a conforming
        split mesh); output port 1 holds the isosurface facets when
        GenerateFacets is on. Cell arrays tvSourceCell and tvBlock.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkUnstructuredGrid"/></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>A tetrahedral unstructured grid with point scalars.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Split By" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" number_of_elements="5" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array whose isosurfaces split the mesh.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="ContourValues" label="Isosurfaces" command="SetValue"
                            number_of_elements="0" number_of_elements_per_command="1" repeat_command="1"
                            set_number_command="SetNumberOfContours" use_index="1">
        <ArrayRangeDomain name="scalar_range">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
            <Property name="SelectInputScalars" function="ArraySelection"/>
          </RequiredProperties>
        </ArrayRangeDomain>
        <Documentation>The isovalues to split along.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GenerateFacets" command="SetGenerateFacets" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Output the isosurface facets on port 1.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InterpolateAttributes" command="SetInterpolateAttributes" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Interpolate every point array to the new points.</Documentation>
      </IntVectorProperty>
      <OutputPort name="Split Mesh" index="0"/>
      <OutputPort name="Isosurface Facets" index="1"/>
      <PropertyGroup label="Isosurfaces"><Property name="ContourValues"/></PropertyGroup>
      <Hints><ShowInMenu category="TetViz"/></Hints>
    </SourceProxy>

    <!-- ============================================================ tvPowerLifting -->
    <SourceProxy name="TetVizPowerLifting" class="tvPowerLifting" label="TetViz Power Lifting" executive="tvPVQuietExecutive">
      <Documentation long_help="Lifts a tetrahedral complex and stores its power spheres (thesis 3.3.4)."
                     short_help="Projectivity proof and power spheres.">
        Looks for heights that make the lifted complex convex (Delaunay fast
        path, local repair, or an LP): when they exist the mesh is projective
        and the cell array PowerSphere sorts it exactly from every viewpoint
        (field data PowerProjectivity and PowerLiftingMessage say what was
        found). A mesh that does not lift is passed through with the message.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkUnstructuredGrid"/></DataTypeDomain>
        <Documentation>A tetrahedral unstructured grid.</Documentation>
      </InputProperty>
      <IntVectorProperty name="NonConvex" command="SetNonConvex" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Also lift the boundary of a non-convex mesh into a triangulation of the weighted points, so that occlusions through concavities sort exactly too (default on).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimeLimit" command="SetTimeLimit" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Seconds the LP may take (0 = no limit).</Documentation>
      </DoubleVectorProperty>
      <Hints><ShowInMenu category="TetViz"/></Hints>
    </SourceProxy>

    <!-- ============================================================ tvTetraRefine -->
    <SourceProxy name="TetVizTetraRefine" class="tvTetraRefine" label="TetViz Tetra Refine" executive="tvPVQuietExecutive">
      <Documentation long_help="Simplification by Delaunay refinement within a field error and a warping bound (thesis 5.3)."
                     short_help="Simplify by refinement, error guaranteed.">
        Starting from the corners of the domain, the datum of largest error is
        inserted into a Delaunay mesh until every input point is within
        MaximumError (percent of the scalar range) of the linear interpolant
        and, for curvilinear grids, within MaximumWarping (percent of the
        bounding-box diagonal) of its position. Input: image data and
        curvilinear grids (refined in their (i,j,k) space) or scattered points.
        Output: tetrahedra on a subset of the input points, with their point
        data and tvInputPointId; field data tvMaxErrorPercent and
        tvMaxWarpingPercent give the accuracy reached. Under MPI the filter works where the data is (the TetViz reader gives the whole dataset to rank 0; an empty piece gives an empty output): the error bound is global, so the mesh is not cut into pieces.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkDataSet"/></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>A grid or point set with point scalars.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" number_of_elements="5" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array whose error is bounded (first component).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="MaximumError" command="SetMaximumError" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Largest field error, percent of the scalar range (epsilon).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumWarping" command="SetMaximumWarping" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Largest warping of a curvilinear grid, percent of the bounding-box diagonal (delta).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Blocks" command="SetBlocks" number_of_elements="3" default_values="1 1 1" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1 1 1"/>
        <Documentation>Blocks per axis refined in parallel and joined conformingly (thesis 5.3.1; grids only). 1 1 1: the whole grid at once.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads for the blocks (0: TBB's default).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RemoveFlatTetrahedra" command="SetRemoveFlatTetrahedra" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Leave out the tetrahedra of zero physical volume that a grid with coincident points gives.</Documentation>
      </IntVectorProperty>
      <Hints><ShowInMenu category="TetViz"/></Hints>
    </SourceProxy>

    <!-- ============================================================ tvTetraDecimate -->
    <SourceProxy name="TetVizTetraDecimate" class="tvTetraDecimate" label="TetViz Tetra Decimate" executive="tvPVQuietExecutive">
      <Documentation long_help="Edge-collapse decimation of a tetrahedral mesh within a field error and a warping bound (thesis 5.4)."
                     short_help="Simplify by decimation, error guaranteed.">
        Collapses edges while every original datum stays within MaximumError
        (percent of the scalar range) of the simplified field and the boundary
        within MaximumWarping (percent of the bounding-box diagonal); the error
        is measured by locating every datum in the new tetrahedra. Input: a
        tetrahedral unstructured grid (TetViz Tetrahedralize first). Output:
        tetrahedra on a subset of the input points, with their point data and
        tvSourcePoint; field data tvMaxErrorPercent, tvMaxWarpingPercent. Under MPI the filter works where the data is (the TetViz reader gives the whole dataset to rank 0; an empty piece gives an empty output): the error bound is global, so the mesh is not cut into pieces.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkUnstructuredGrid"/></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point"/>
        <Documentation>A tetrahedral unstructured grid with point scalars.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" number_of_elements="5" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array whose error is bounded (Component chooses its component).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="MaximumError" command="SetMaximumError" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Largest field error, percent of the scalar range (epsilon).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumWarping" command="SetMaximumWarping" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Largest boundary warping, percent of the bounding-box diagonal (delta).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Component" command="SetComponent" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="-1"/>
        <Documentation>Component of the scalar array (-1: the magnitude).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MergeCoincidentPoints" command="SetMergeCoincidentPoints" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Merge exactly coincident points first (the collapsed grid lines of Blunt Fin) and drop the tetrahedra that then have a repeated vertex.</Documentation>
      </IntVectorProperty>
      <Hints><ShowInMenu category="TetViz"/></Hints>
    </SourceProxy>

    <!-- ============================================================ tvMultiresBuild -->
    <SourceProxy name="TetVizMultiresBuild" class="tvMultiresBuild" label="TetViz Multires Build" executive="tvPVQuietExecutive">
      <Documentation long_help="The historical multiresolution model of a dataset (thesis 6.2)."
                     short_help="Build a multiresolution model.">
        Simplifies the input with a recorded history, by refinement (coarse to
        fine, any grid or point set) or by decimation (fine to coarse, a
        tetrahedral unstructured grid), and outputs every tetrahedron that ever
        existed with its life interval of accuracy (cell arrays tvBorn, tvDies,
        fractions). TetViz Multires Extract takes levels of detail from it. Under MPI the filter works where the data is (the TetViz reader gives the whole dataset to rank 0; an empty piece gives an empty output): the error bound is global, so the mesh is not cut into pieces.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkDataSet"/></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>A grid or point set (refinement) or a tetrahedral grid (decimation) with point scalars.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" number_of_elements="5" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array the simplification bounds the error of.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Method" command="SetMethod" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum"><Entry value="0" text="Refine"/><Entry value="1" text="Decimate"/></EnumerationDomain>
        <Documentation>Refine (Delaunay refinement, coarse to fine) or Decimate (edge collapses, fine to coarse).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LimitError" command="SetLimitError" number_of_elements="1" default_values="-1">
        <DoubleRangeDomain name="range" min="-1" max="100"/>
        <Documentation>Where the history stops, percent: refinement, the finest accuracy; decimation, the coarsest. Negative: 0 for refinement (full resolution), 4 for decimation.</Documentation>
      </DoubleVectorProperty>
      <Hints><ShowInMenu category="TetViz"/></Hints>
    </SourceProxy>

    <!-- ============================================================ tvMultiresExtract -->
    <SourceProxy name="TetVizMultiresExtract" class="tvMultiresExtract" label="TetViz Multires Extract" executive="tvPVQuietExecutive">
      <Documentation long_help="A level of detail of a multiresolution model (thesis 6.2), uniform or of variable resolution (6.3)."
                     short_help="Extract a level of detail.">
        The tetrahedra alive at accuracy Error (tvBorn &lt;= Error &lt; tvDies)
        of a model made by TetViz Multires Build (or read from its .vtu): a
        conforming mesh whose field error and warping are within Error. The
        search structure is kept, so changing Error costs only the query.
        With MaximumNumberOfTets &gt; 0, the finest level within that many
        tetrahedra (not finer than Error). Variable resolution: with Use Focus,
        FocusError inside the focus sphere; with Use Transfer Function,
        TransferFunctionError where the chosen opacity function is above
        TransferFunctionOpacityThreshold; Error elsewhere. The mesh is always
        conforming (the selective refinement of the model's fragment DAG).
        Optional second input Data: the dataset the model was built from; any
        other dataset is refused with one error, and with MeasureAccuracy the
        output's error and warping are measured at every datum (field data
        tvMeasuredError, tvMeasuredWarping).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkUnstructuredGrid"/></DataTypeDomain>
        <Documentation>A multiresolution model (cell arrays tvBorn, tvDies, or the history arrays tvCreatedBy, tvDestroyedBy).</Documentation>
      </InputProperty>
      <InputProperty name="Data" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkDataSet"/></DataTypeDomain>
        <Hints><Optional/></Hints>
        <Documentation>Optional: the dataset the model was built from (same points and scalars, else an error); its point arrays go to the output.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Error" command="SetError" number_of_elements="1" default_values="1.0" animateable="1">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Accuracy of the level of detail, percent of the scalar range (field error) and of the bounding-box diagonal (warping); outside the focus and where the transfer function is transparent.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="MaximumNumberOfTets" command="SetMaximumNumberOfTets" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Tetrahedra budget (0: none): the finest level within that many tetrahedra. With a focus or a transfer function, every accuracy is raised to the smallest model accuracy for which the output fits.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="UseFocus" command="SetFocus" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Variable resolution in a sphere (thesis 6.5, space-based acceptance): FocusError inside it, Error outside.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="FocusCenter" command="SetFocusCenter" number_of_elements="3" default_values="0 0 0">
        <Documentation>Centre of the focus sphere (model coordinates).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FocusRadius" command="SetFocusRadiusValue" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Radius of the focus sphere (model coordinates, &gt; 0).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FocusError" command="SetFocusError" number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Accuracy inside the focus sphere, percent.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseTransferFunction" command="SetTransferFunctionAcceptance" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Variable resolution by field value (thesis 6.5, range-based acceptance): TransferFunctionError where the opacity function shows the field (any non-zero opacity, or above TransferFunctionOpacityThreshold), Error elsewhere. The function is over the model's scalars. Editing the function does not re-execute the filter by itself: apply again.</Documentation>
      </IntVectorProperty>
      <ProxyProperty name="TransferFunction" command="SetTransferFunctionObject">
        <ProxyGroupDomain name="groups"><Group name="piecewise_functions"/></ProxyGroupDomain>
        <Documentation>The opacity function (e.g. the volume representation's scalar opacity function of the model's scalar array).</Documentation>
      </ProxyProperty>
      <DoubleVectorProperty name="TransferFunctionError" command="SetTransferFunctionError" number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Accuracy where the transfer function shows the field, percent.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TransferFunctionOpacityThreshold" command="SetTransferFunctionOpacityThreshold" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>The opacity above which a scalar counts as shown (0: any non-zero opacity).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MeasureAccuracy" command="SetMeasureAccuracy" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Measure the output's error and warping at every datum of the Data input (field data tvMeasuredError, tvMeasuredWarping).</Documentation>
      </IntVectorProperty>
      <Hints><ShowInMenu category="TetViz"/></Hints>
    </SourceProxy>

  </ProxyGroup>
</ServerManagerConfiguration>
