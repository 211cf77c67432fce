<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <!-- ============================================================ tvDatasetReader -->
    <SourceProxy name="TetVizReader" class="tvPVDatasetReader" label="TetViz Reader" executive="tvPVQuietExecutive">
      <Documentation long_help="One reader for the datasets TetViz works on (PLOT3D with its q file, SLC, raw volumes, VTK files)."
                     short_help="Read PLOT3D, SLC, raw and VTK datasets.">
        The format is chosen from the file's extension: PLOT3D (.bin, .xyz;
        the solution file is QFileName, or the grid file's name with its last
        "xyz" replaced by "q"; scalar function ScalarFunctionNumber), SLC
        (.slc), raw volumes (.raw, with the Raw* options; a cube is inferred
        from the file size when RawDimensions is 0 0 0), legacy VTK (.vtk) and
        VTK XML. Every failure (missing file, wrong size, missing array) is
        one error message and an empty output. In a parallel run a structured
        dataset (PLOT3D, .vti, .slc, raw) is cut by extent: each rank gets its
        block of hexahedra (neighbours share a point layer; each hexahedron on
        one rank), and TetVizTetrahedralize gives each rank its share of the
        serial tets. With DistributeStructured off (and for unstructured
        files) rank 0 gets the whole dataset, the other ranks nothing.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>The file to read (for PLOT3D, the grid file).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="QFileName" command="SetQFileName" number_of_elements="1" default_values="" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>PLOT3D solution (q) file; empty = derived from FileName (bluntfinxyz.bin -> bluntfinq.bin).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="ScalarFunctionNumber" command="SetScalarFunctionNumber" number_of_elements="1" default_values="100">
        <EnumerationDomain name="enum">
          <Entry value="-1" text="None"/>
          <Entry value="100" text="Density"/>
          <Entry value="110" text="Pressure"/>
          <Entry value="120" text="Temperature"/>
          <Entry value="140" text="Stagnation Energy"/>
          <Entry value="153" text="Velocity Magnitude"/>
        </EnumerationDomain>
        <Documentation>PLOT3D scalar function (100 density, 110 pressure, 140 stagnation energy, 153 velocity magnitude; -1 none).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="ScalarArrayName" command="SetScalarArrayName" number_of_elements="1" default_values="" animateable="0">
        <Documentation>Point array to make the active scalars (empty = the reader's choice).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="RawDimensions" command="SetRawDimensions" number_of_elements="3" default_values="0 0 0">
        <Documentation>Raw volumes: the dimensions (0 0 0 = a cube inferred from the file size).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RawScalarType" command="SetRawScalarType" number_of_elements="1" default_values="3">
        <EnumerationDomain name="enum">
          <Entry value="2" text="char"/>
          <Entry value="3" text="unsigned char"/>
          <Entry value="4" text="short"/>
          <Entry value="5" text="unsigned short"/>
          <Entry value="6" text="int"/>
          <Entry value="7" text="unsigned int"/>
          <Entry value="10" text="float"/>
          <Entry value="11" text="double"/>
        </EnumerationDomain>
        <Documentation>Raw volumes: the type of the values (VTK scalar type; default unsigned char).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RawNumberOfComponents" command="SetRawNumberOfComponents" number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1" max="4"/>
        <Documentation>Raw volumes: components per voxel.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RawHeaderSize" command="SetRawHeaderSize" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Raw volumes: bytes to skip at the start of the file.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RawBigEndian" command="SetRawBigEndian" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Raw volumes: multi-byte values are big-endian.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="RawSpacing" command="SetRawSpacing" number_of_elements="3" default_values="1 1 1">
        <Documentation>Raw volumes: the voxel spacing.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RawOrigin" command="SetRawOrigin" number_of_elements="3" default_values="0 0 0">
        <Documentation>Raw volumes: the origin.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="DistributeStructured" command="SetDistributeStructured" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Parallel runs: each rank reads its sub-extent of a structured dataset (on, the default); off: the whole dataset on rank 0 (for filters whose result depends on all of the data at once, e.g. simplification with a global error bound).</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="PLOT3D">
        <Property name="QFileName"/><Property name="ScalarFunctionNumber"/>
      </PropertyGroup>
      <PropertyGroup label="Raw volumes">
        <Property name="RawDimensions"/><Property name="RawScalarType"/><Property name="RawNumberOfComponents"/>
        <Property name="RawHeaderSize"/><Property name="RawBigEndian"/><Property name="RawSpacing"/><Property name="RawOrigin"/>
      </PropertyGroup>
      <Hints>
        <ReaderFactory extensions="bin xyz slc raw" file_description="TetViz dataset (PLOT3D, SLC, raw)"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
