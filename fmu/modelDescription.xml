<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Mechanoreception" guid="{5c86c9c4-0094-5ab7-9e9a-c43da4defa68}" description="Pressure-only proprioception and contact sensing for an antagonistic-bellows soft gripper" author="mechanoreception project" version="0.1.0" generationTool="mechanoreception-fmu 0.1.0 (Rust fmi2 layer)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Mechanoreception" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="kPa" factor="0.001"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="N/mm" factor="0.001"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="mm2" factor="1000000"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="g" factor="1000"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N/s">
      <BaseUnit kg="1" m="1" s="-3"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="N/m3">
      <BaseUnit kg="1" m="-2" s="-2"/>
    </Unit>
    <Unit name="N/m5">
      <BaseUnit kg="1" m="-4" s="-2"/>
    </Unit>
    <Unit name="Pa/s">
      <BaseUnit kg="1" m="-1" s="-3"/>
      <DisplayUnit name="kPa/s" factor="0.001"/>
    </Unit>
    <Unit name="m2/m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm2/mm" factor="1000"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="m3/(s Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
      <DisplayUnit name="dm3/(s bar)" factor="100000000"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events such as contact detected or contact lost"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (always logged)"/>
    <Category name="logAll" description="All of the above and every model-specific category"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="P1" valueReference="0" description="Pressure of the active chamber (absolute; gauge if gauge_inputs)" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="kPa" start="101325"/>
    </ScalarVariable>
    <ScalarVariable name="P2" valueReference="1" description="Pressure of the sealed passive chamber (absolute; gauge if gauge_inputs)" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="kPa" start="101325"/>
    </ScalarVariable>
    <ScalarVariable name="valve_inflate" valueReference="2" description="Inflation valve of the active chamber is open" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="valve_exhaust" valueReference="3" description="Exhaust valve of the active chamber is open (both closed: passive mode)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="gravity_dir" valueReference="4" description="-Y_G.Z_U: 1 when the gripper points down, 0 horizontal (A23)" causality="input" variability="continuous">
      <Real min="-1" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="10" description="Actuator displacement (&gt; 0 closes the fingers), Eq. 22" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="y_dot" valueReference="11" description="Actuator velocity" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="12" description="Crank angle from the inverse of A7" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="x_f" valueReference="13" description="Right fingertip position (contour trace)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="F_e" valueReference="14" description="External contact force per finger from the momentum observer, Eq. 27-34" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness" valueReference="15" description="Object stiffness per finger since contact onset" causality="output" variability="continuous">
      <Real unit="N/m" displayUnit="N/mm"/>
    </ScalarVariable>
    <ScalarVariable name="contact" valueReference="16" description="Contact established (debounced F_e &gt; detect.mu_cd, detect.onset_sigmas times F_e_sigma above zero at the onset)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="contact_lost" valueReference="17" description="Contact loss latched (dF_e/dt &lt; detect.mu_cld)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stiffness_valid" valueReference="18" description="Compression since onset reached detect.min_travel" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="leak_suspected" valueReference="19" description="The two passive-mode displacement estimates disagree persistently" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sensor_fault" valueReference="20" description="Last sample rejected (last valid output repeated), y beyond the linkage&apos;s reach, or a sensor offset being compensated" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="F_e_sigma" valueReference="21" description="1-sigma uncertainty of F_e: observer.sigma_model, the sensor noise through the observer at its present gain, and the lag of a transient not yet caught up" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="at_stop" valueReference="22" description="The slider is at (or bouncing on) an end stop: y within stop.band of stop.y_min or stop.y_max, or was less than stop.hold ago. The stop&apos;s force is not reported: F_e is the external force alone, held from before the arrival through impacts and a loaded stop, followed where the one-way stop leaves it observable (at most 0 at the upper stop, at least 0 at the lower); F_e_sigma grows by stop.drift per second while it is held; no contact is declared" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="p_atm" valueReference="100" description="Atmospheric pressure, added to gauge inputs (ERRATA 5)" causality="parameter" variability="tunable">
      <Real unit="Pa" displayUnit="kPa" min="0" start="101325"/>
    </ScalarVariable>
    <ScalarVariable name="gauge_inputs" valueReference="101" description="P1 and P2 are gauge pressures (true) or absolute (false)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="p_min" valueReference="102" description="Lowest plausible absolute sensor pressure; below is a sensor fault" causality="parameter" variability="tunable">
      <Real unit="Pa" displayUnit="kPa" min="0" start="1325"/>
    </ScalarVariable>
    <ScalarVariable name="p_max" valueReference="103" description="Highest plausible absolute sensor pressure; above is a sensor fault" causality="parameter" variability="tunable">
      <Real unit="Pa" displayUnit="kPa" min="0" start="401325"/>
    </ScalarVariable>
    <ScalarVariable name="bellows.d" valueReference="200" description="Inner (clamped) diameter d" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.025"/>
    </ScalarVariable>
    <ScalarVariable name="bellows.t" valueReference="201" description="Wall thickness t" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="bellows.N" valueReference="202" description="Number of convolutions N" causality="parameter" variability="fixed">
      <Real min="1" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="bellows.D0" valueReference="203" description="Initial outer diameter D0" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.032"/>
    </ScalarVariable>
    <ScalarVariable name="bellows.h0" valueReference="204" description="Initial length of one convolution h0" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.006"/>
    </ScalarVariable>
    <ScalarVariable name="bellows.E" valueReference="205" description="Young&apos;s modulus E of the wall" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="kPa" min="0" start="172000000"/>
    </ScalarVariable>
    <ScalarVariable name="bellows.mu" valueReference="206" description="Poisson&apos;s ratio of the wall" causality="parameter" variability="fixed">
      <Real min="0" max="0.5" start="0.439"/>
    </ScalarVariable>
    <ScalarVariable name="calib.S" valueReference="300" description="Effective length of the passive chamber S2 = N h0 + S_inactive (Eq. 22, ERRATA 5)" causality="parameter" variability="tunable">
      <Real unit="m" displayUnit="mm" min="0" start="0.058658"/>
    </ScalarVariable>
    <ScalarVariable name="calib.P0" valueReference="301" description="Rest pressure of the passive chamber P0,2 (absolute)" causality="parameter" variability="tunable">
      <Real unit="Pa" displayUnit="kPa" min="0" start="101325"/>
    </ScalarVariable>
    <ScalarVariable name="calib.tare_at_init" valueReference="302" description="Take P0,2 from the first valid P2 sample (gripper at rest at start-up)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="calib.tau_th" valueReference="303" description="Thermal time constant of the sealed chamber; 0 = isothermal Eq. 22 (ERRATA 6)" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="calib.S1" valueReference="304" description="Effective length of the active chamber S1 (passive-mode second measurement)" causality="parameter" variability="tunable">
      <Real unit="m" displayUnit="mm" min="0" start="0.058658"/>
    </ScalarVariable>
    <ScalarVariable name="calib.spring_model" valueReference="305" description="Restoring-force law: 0 linear k_a y (Eq. 24), 1 analytic F_a(y) (Eq. 16), 2 odd polynomial k1 y + k3 y^3 + k5 y^5" causality="parameter" variability="tunable">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="calib.k_a" valueReference="306" description="Linear antagonistic stiffness k_a (paper: 2.3167 N/mm)" causality="parameter" variability="tunable">
      <Real unit="N/m" displayUnit="N/mm" min="0" start="2316.7"/>
    </ScalarVariable>
    <ScalarVariable name="calib.k1" valueReference="307" description="Odd polynomial: linear coefficient k1" causality="parameter" variability="tunable">
      <Real unit="N/m" displayUnit="N/mm" start="2316.7"/>
    </ScalarVariable>
    <ScalarVariable name="calib.k3" valueReference="308" description="Odd polynomial: cubic coefficient k3" causality="parameter" variability="tunable">
      <Real unit="N/m3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="calib.k5" valueReference="309" description="Odd polynomial: quintic coefficient k5" causality="parameter" variability="tunable">
      <Real unit="N/m5" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="calib.P1_offset" valueReference="310" description="Zero offset of the P1 sensor (its reading above the true pressure), subtracted from every P1 sample; mechano calibrate --force measures it with the active chamber vented" causality="parameter" variability="tunable">
      <Real unit="Pa" displayUnit="kPa" min="-20000" max="20000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.A_eff" valueReference="400" description="Effective piston area at y = 0: F_a = A_eff(y) (P1 - P2) (paper: pi d^2/4)" causality="parameter" variability="fixed">
      <Real unit="m2" displayUnit="mm2" min="0" start="0.0004908738521234052"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.dA_eff_dy" valueReference="401" description="Change of the piston area with extension: A_eff(y) = A_eff + dA_eff_dy y (0: the paper&apos;s constant area)" causality="parameter" variability="fixed">
      <Real unit="m2/m" displayUnit="mm2/mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.C_tube" valueReference="402" description="Sonic conductance of the tube between the P1 sensor and the active chamber; F_a uses the chamber pressure P1 - dP of that flow (0: sensor on the chamber, no drop)" causality="parameter" variability="tunable">
      <Real unit="m3/(s Pa)" displayUnit="dm3/(s bar)" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.tau_line" valueReference="403" description="Time constant of the line to the P1 sensor (its transit time l/c); F_a uses P1 + tau_line dP1/dt (0: no line)" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.L" valueReference="500" description="|AB|, slider-to-crank link" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.R" valueReference="501" description="|CB|, crank radius" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.l" valueReference="502" description="|CD| = |EF|, crank pivot to finger joint" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.y_C" valueReference="503" description="y of the fixed crank pivot C (x_C = 0, ERRATA 7)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" start="0.022360679774997894"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.theta_0" valueReference="504" description="Fixed angle between CD and CB" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.beta_0" valueReference="505" description="Fixed angle between CD and the centre of mass of link 3" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0.7853981633974483"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.x_tip" valueReference="506" description="Fingertip offset along x from joint D: x_f = l sin(theta - theta_0) + x_tip" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.y_E" valueReference="507" description="y of the fixed pivot E" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" start="0.022360679774997894"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.r_c2" valueReference="508" description="Distance A to the centre of mass of link 2" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" start="0.015"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.r_c3" valueReference="509" description="Distance C to the centre of mass of link 3" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.r_c4" valueReference="510" description="Distance E to the centre of mass of link 4" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" start="0.025"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.s" valueReference="511" description="Offset of link 5&apos;s centre of mass from D along x (A5)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" start="-0.02"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.h" valueReference="512" description="Offset of link 5&apos;s centre of mass from D along y (A5)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.m1" valueReference="513" description="Mass of the slider (link 1, shared by both sides)" causality="parameter" variability="fixed">
      <Real unit="kg" displayUnit="g" min="0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.m2" valueReference="514" description="Mass of link 2" causality="parameter" variability="fixed">
      <Real unit="kg" displayUnit="g" min="0" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.m3" valueReference="515" description="Mass of link 3" causality="parameter" variability="fixed">
      <Real unit="kg" displayUnit="g" min="0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.m4" valueReference="516" description="Mass of link 4" causality="parameter" variability="fixed">
      <Real unit="kg" displayUnit="g" min="0" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.m5" valueReference="517" description="Mass of the finger (link 5)" causality="parameter" variability="fixed">
      <Real unit="kg" displayUnit="g" min="0" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.I2" valueReference="518" description="Moment of inertia of link 2 about its centre of mass" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="3.7499999999999996e-7"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.I3" valueReference="519" description="Moment of inertia of link 3 about its centre of mass" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="2.0833333333333334e-6"/>
    </ScalarVariable>
    <ScalarVariable name="linkage.I4" valueReference="520" description="Moment of inertia of link 4 about its centre of mass" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="1.0416666666666667e-6"/>
    </ScalarVariable>
    <ScalarVariable name="observer.K_O" valueReference="600" description="Momentum-observer gain K_O (Eq. 30-32)" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="observer.dt" valueReference="601" description="Internal sample period; each fmi2DoStep runs whole periods" causality="parameter" variability="fixed">
      <Real unit="s" displayUnit="ms" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="observer.omega_v" valueReference="602" description="Bandwidth of the velocity filter" causality="parameter" variability="tunable">
      <Real unit="rad/s" min="0" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="observer.omega_max" valueReference="606" description="Highest bandwidth of the velocity filter during a force transient; at most omega_v keeps it fixed" causality="parameter" variability="tunable">
      <Real unit="rad/s" min="0" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="observer.K_max" valueReference="603" description="Highest observer gain during a force transient; at most K_O keeps the gain fixed at K_O" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0" start="500"/>
    </ScalarVariable>
    <ScalarVariable name="observer.n_sigma" valueReference="604" description="Transient threshold: the mean innovation must exceed this many of its standard deviations before the observer gain rises" causality="parameter" variability="tunable">
      <Real min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="observer.sigma_model" valueReference="605" description="Model part of F_e_sigma (friction, spring-law misfit), N" causality="parameter" variability="tunable">
      <Real unit="N" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="observer.lag_match" valueReference="607" description="Compare the momentum with the model&apos;s prediction given the velocity filter&apos;s lag (no speed error in free swings; slower response to the pressures, not for closed force loops)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="detect.mu_cd" valueReference="700" description="Contact threshold mu_cd" causality="parameter" variability="tunable">
      <Real unit="N" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="detect.hysteresis" valueReference="701" description="Release hysteresis: contact ends below mu_cd - hysteresis" causality="parameter" variability="tunable">
      <Real unit="N" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="detect.debounce" valueReference="702" description="Time a threshold crossing must persist" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="detect.mu_cld" valueReference="703" description="Contact-loss threshold mu_cld on the filtered dF_e/dt (negative)" causality="parameter" variability="tunable">
      <Real unit="N/s" max="0" start="-50"/>
    </ScalarVariable>
    <ScalarVariable name="detect.tau_fdot" valueReference="704" description="Time constant of the dF_e/dt low-pass (0 = raw difference)" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="detect.loss_arm" valueReference="707" description="Time after the contact onset before a contact loss can be declared (the bounce of an impact is not a loss)" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="detect.min_travel" valueReference="705" description="Compression after onset before the stiffness is reported valid" causality="parameter" variability="tunable">
      <Real unit="m" displayUnit="mm" min="0" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="detect.forgetting" valueReference="706" description="Forgetting factor of the stiffness fit (1 = plain least squares)" causality="parameter" variability="tunable">
      <Real min="0" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="detect.loss_depth" valueReference="708" description="Contact loss also needs F_e to fall this fraction below its level before the drop (a lost object takes all of the force; valve and ringing dips take less)" causality="parameter" variability="tunable">
      <Real min="0" max="1" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="detect.loss_travel" valueReference="709" description="Contact loss also needs the fingertip to have closed this far since the fall began (a lost object no longer stops the fingers; a dip of the estimate moves them less)" causality="parameter" variability="tunable">
      <Real unit="m" displayUnit="mm" min="0" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="detect.loss_hold_tau" valueReference="710" description="Contact loss also needs the fingertip closed past where the touch holds the fingers: that place follows the tip inward at once and outward through this lag (the ringing&apos;s swings move it little)" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="detect.onset_sigmas" valueReference="711" description="Contact onset also needs F_e this many F_e_sigma above zero (an estimate the estimator cannot tell from no force is not a contact; 0 switches the check off)" causality="parameter" variability="tunable">
      <Real min="0" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="passive.leak_threshold" valueReference="800" description="Displacement disagreement |y1 - y2| that counts towards a leak" causality="parameter" variability="tunable">
      <Real unit="m" displayUnit="mm" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="passive.leak_time" valueReference="801" description="How long the disagreement must persist" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="passive.noise_p1" valueReference="802" description="Standard deviation of the P1 sensor noise" causality="parameter" variability="tunable">
      <Real unit="Pa" displayUnit="kPa" min="0" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="passive.noise_p2" valueReference="803" description="Standard deviation of the P2 sensor noise" causality="parameter" variability="tunable">
      <Real unit="Pa" displayUnit="kPa" min="0" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="passive.settle_time" valueReference="804" description="After sealing, the passive reference keeps following the samples this long" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="stop.y_min" valueReference="1000" description="Lower stroke limit of the slider (fingers open)" causality="parameter" variability="tunable">
      <Real unit="m" displayUnit="mm" start="-0.015"/>
    </ScalarVariable>
    <ScalarVariable name="stop.y_max" valueReference="1001" description="Upper stroke limit of the slider (fingers closed)" causality="parameter" variability="tunable">
      <Real unit="m" displayUnit="mm" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="stop.band" valueReference="1002" description="Distance from a stroke limit within which the slider counts as at the stop" causality="parameter" variability="tunable">
      <Real unit="m" displayUnit="mm" min="0" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="stop.hold" valueReference="1003" description="How long the stop state outlasts the band (the ringing after an impact)" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="stop.drift" valueReference="1004" description="How fast the external force may change unobserved at an end stop: the sigma of the estimate held there grows by this much per second" causality="parameter" variability="tunable">
      <Real unit="N/s" min="0" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="stop.sigma_speed" valueReference="1005" description="At an end stop, the observer&apos;s error per m/s of slider speed (the velocity filter&apos;s lag, unmodelled friction): its estimate is weighted by it there, and the force held from the arrival is corrected by it" causality="parameter" variability="tunable">
      <Real unit="N.s/m" min="0" start="6"/>
    </ScalarVariable>
    <ScalarVariable name="stop.v_rest" valueReference="1006" description="Speed below which a slider in the stop&apos;s band rests on the stop; leaving from rest faster than this voids the estimate held there" causality="parameter" variability="tunable">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="faults.stuck_readings" valueReference="900" description="A reading equal to this many readings before it is a stuck sensor or a dropout (0 = off; needs a sensor whose noise exceeds its resolution)" causality="parameter" variability="tunable">
      <Real min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="faults.max_rate_p1" valueReference="901" description="Fastest physical change of P1; a larger jump (plus 10 passive.noise_p1) is a spike (0 = off)" causality="parameter" variability="tunable">
      <Real unit="Pa/s" displayUnit="kPa/s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="faults.max_rate_p2" valueReference="902" description="Fastest physical change of P2; a larger jump (plus 10 passive.noise_p2) is a spike (0 = off)" causality="parameter" variability="tunable">
      <Real unit="Pa/s" displayUnit="kPa/s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="faults.step_time" valueReference="903" description="A jumped level persisting this long is an offset step and is compensated (0 = never)" causality="parameter" variability="tunable">
      <Real unit="s" displayUnit="ms" min="0" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
