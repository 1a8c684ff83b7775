<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE JANFEAInput SYSTEM "NairnMPM.dtd">
<JANFEAInput version="3">
  <Header>
    <Description>
Seed copper, MGEOSMaterial (Type 17) + JohnsonCook, 2015 code (262e8c33).
Homogeneous simple shear: every grid node has vx = 1000*y mm/s (y in mm), vy = vz = 0, so
F12(t) = 1e3/s * t (0.1 at t = 0.1 ms), a constant velocity gradient L12 = 1e3 /s.
    </Description>
    <Analysis>12</Analysis>
  </Header>
  <MPMHeader>
    <MPMMethod>2</MPMMethod>   <!-- legacy enum: 0 USF, 1 USL, 2 USAVG, 3 SZS -->
    <GIMP type="Dirac"/>
    <MatlPtsPerElement>1</MatlPtsPerElement>
    <TimeStep units="ms">1e-5</TimeStep>
    <MaxTime units="ms">0.1000005</MaxTime>
    <ArchiveTime units="ms">0.0005</ArchiveTime>
    <ArchiveRoot>archive/run.</ArchiveRoot>
    <MPMArchiveOrder>iYYYYYNYYYNNY?NYNN</MPMArchiveOrder>
    <StressFreeTemp>298</StressFreeTemp>
    <DefGradTerms>2</DefGradTerms>
  </MPMHeader>
  <Mesh>
    <Grid xmin="-2" xmax="4" ymin="-2" ymax="3" zmin="-2" zmax="3">
      <Horiz nx="6"/>
      <Vert ny="5"/>
      <Depth nz="5"/>
    </Grid>
  </Mesh>
  <MaterialPoints>
    <Body mat="1" temp="298" vx="500" vy="0" vz="0">
      <Box xmin="0" xmax="1" ymin="0" ymax="1" zmin="0" zmax="1"/>
    </Body>
  </MaterialPoints>
  <Material Type="17" Name="Copper (seed)">
    <rho>8.96</rho>
    <G>48000</G>
    <C0>3933</C0>
    <S1>1.5</S1>
    <gamma0>1.99</gamma0>
    <Cv>385</Cv>
    <kCond>401</kCond>
    <Hardening>JohnsonCook</Hardening>
    <Ajc>90</Ajc>
    <Bjc>292</Bjc>
    <njc>0.31</njc>
    <Cjc>0.025</Cjc>
    <ep0jc>1</ep0jc>
    <Tmjc>1356</Tmjc>
    <mjc>1.09</mjc>
  </Material>
  <GridBCs>
    <BCBox xmin="-2.5" xmax="4.5" ymin="-2.5" ymax="3.5" zmin="-2.5" zmax="3.5">
      <DisBC dir="1" style="6" function="1000*y"/>
      <DisBC dir="2" style="1" vel="0"/>
      <DisBC dir="3" style="1" vel="0"/>
    </BCBox>
  </GridBCs>
  <Thermal>
    <EnergyCoupling/>
  </Thermal>
</JANFEAInput>
