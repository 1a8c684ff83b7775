<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE JANFEAInput SYSTEM "NairnMPM.dtd">
<JANFEAInput version="3">
  <Header>
    <Description>
Seed PMMA, MGEOSMaterial (Type 17) + Nonlinear hardening (yield 40 MPa, Khard 190, nhard 0.3),
2015 code (262e8c33). Uniaxial strain along x at 1e4 /s to F11 = 0.9 at 0.01 ms, then unloading at
1e4 /s to F11 = 0.95 at 0.015 ms. Every node: vx = x dF11/dt / F11 (mm/s); the switch
H = sign(t - 0.009995) (2015 mathexpr: 1 if positive, else 0) lies between steps (dt = 1e-5 ms).
    </Description>
    <Analysis>12</Analysis>
  </Header>
  <MPMHeader>
    <MPMMethod>2</MPMMethod>   <!-- legacy enum: 0 USF, 1 USL, 2 USAVG, 3 SZS -->
    <GIMP type="Dirac"/>
    <MatlPtsPerElement>1</MatlPtsPerElement>
    <TimeStep units="ms">1e-5</TimeStep>
    <MaxTime units="ms">0.0150005</MaxTime>
    <ArchiveTime units="ms">5e-05</ArchiveTime>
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
    <Body mat="1" temp="298" vx="-5000" vy="0" vz="0">
      <Box xmin="0" xmax="1" ymin="0" ymax="1" zmin="0" zmax="1"/>
    </Body>
  </MaterialPoints>
  <Material Type="17" Name="PMMA">
    <rho>1.18</rho>
    <G>1075</G>
    <C0>2300</C0>
    <S1>1.82</S1>
    <gamma0>1.82</gamma0>
    <Cv>1466</Cv>
    <kCond>0.2</kCond>
    <Hardening>Nonlinear</Hardening>
    <yield>40</yield>
    <Khard>190</Khard>
    <nhard>0.3</nhard>
  </Material>
  <GridBCs>
    <BCBox xmin="-2.5" xmax="4.5" ymin="-2.5" ymax="3.5" zmin="-2.5" zmax="3.5">
      <DisBC dir="1" style="6" function="1000*x*(-10+20*sign(t-0.009995))/(1-10*t+20*(t-0.01)*sign(t-0.009995))"/>
      <DisBC dir="2" style="1" vel="0"/>
      <DisBC dir="3" style="1" vel="0"/>
    </BCBox>
  </GridBCs>
  <Thermal>
    <EnergyCoupling/>
  </Thermal>
</JANFEAInput>
