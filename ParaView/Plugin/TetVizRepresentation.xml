<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ============================================================ "TetViz Volume" -->
    <RepresentationProxy name="TetVizVolumeRepresentation"
                         class="tvPVProjectedTetrahedraRepresentation"
                         processes="client|renderserver|dataserver"
                         si_class="vtkSIUnstructuredGridVolumeRepresentationProxy"
                         base_proxygroup="representations"
                         base_proxyname="UnstructuredGridVolumeRepresentation">
      <Documentation>
        ParaView's unstructured-grid volume representation with TetViz's exact
        projected tetrahedra (tvProjectedTetrahedraMapper): the colour map and
        opacity map of the transfer-function editor, the power-diagram
        visibility sort, and isosurfaces of a discontinuous transfer function.
      </Documentation>
      <IntVectorProperty name="DiscontinuityRendering" command="SetDiscontinuityRendering"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Split"/>
          <Entry value="1" text="Trivial Facet Behind"/>
          <Entry value="2" text="Trivial Facet In Front"/>
          <Entry value="3" text="Vertex Colors"/>
        </EnumerationDomain>
        <Documentation>How the isosurfaces of the discontinuous transfer
        function are rendered: Split (thesis chapter 4: crossed tetrahedra
        split on the fly) or the trivial renderings for comparison.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DTFIsosurfaces" command="AddIsosurface" clean_command="RemoveAllIsosurfaces"
                            repeat_command="1" number_of_elements_per_command="5"
                            number_of_elements="0" default_values="">
        <Documentation>Isosurfaces inside the volume, 5 numbers each: value, red,
        green, blue, opacity (a discontinuous transfer function whose base is the
        colour and opacity maps). Empty: the maps alone.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="IsosurfaceShading" command="SetIsosurfaceShading"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Shade the DTF isosurfaces with a headlight.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TerminationTransmittance" command="SetTerminationTransmittance"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Stop compositing a pixel once its transmittance falls below this (0 = exact).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="IntermixIntersectingGeometry" command="SetIntermixIntersectingGeometry"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Clip the rays by the opaque geometry already drawn.</Documentation>
      </IntVectorProperty>
    </RepresentationProxy>

    <Extension name="UnstructuredGridRepresentation">
      <Documentation>Adds "TetViz Volume" to the representations of unstructured grids.</Documentation>
      <RepresentationType subproxy="TetVizVolumeRepresentation" text="TetViz Volume"/>
      <SubProxy>
        <Proxy name="TetVizVolumeRepresentation" proxygroup="representations"
               proxyname="TetVizVolumeRepresentation"/>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="TetViz Volume">
            <Property name="DiscontinuityRendering"/>
            <Property name="DTFIsosurfaces"/>
            <Property name="IsosurfaceShading"/>
            <Property name="TerminationTransmittance" panel_visibility="advanced"/>
            <Property name="IntermixIntersectingGeometry" panel_visibility="advanced"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="TetViz Volume"/>
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
