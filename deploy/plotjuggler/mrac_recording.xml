<?xml version='1.0' encoding='UTF-8'?>
<!-- PlotJuggler 3 layout for an mrac-record recording (docs/operations.md, "PlotJuggler"):
     tools/plotjuggler_csv.py RECORDING writes the files named below (time axis time_s) and a
     copy of this layout that loads them. tools_plotjuggler_layout_test checks every curve and
     file against the recorder's CSV headers. -->
<root>
 <tabbed_widget name="Main Window" parent="main_window">
  <Tab tab_name="tracking" containers="1">
   <Container>
    <DockSplitter orientation="-" count="4" sizes="0.250000;0.250000;0.250000;0.250000">
     <DockArea name="joint 1: theta and theta_d, rad">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="JointState_joint1/position_rad" color="#0072B2"/>
       <curve name="JointSetpoint_joint1/position_rad" color="#E69F00"/>
      </plot>
     </DockArea>
     <DockArea name="joint 2: theta and theta_d, rad">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="JointState_joint2/position_rad" color="#0072B2"/>
       <curve name="JointSetpoint_joint2/position_rad" color="#E69F00"/>
      </plot>
     </DockArea>
     <DockArea name="joint 3: theta and theta_d, rad">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="JointState_joint3/position_rad" color="#0072B2"/>
       <curve name="JointSetpoint_joint3/position_rad" color="#E69F00"/>
      </plot>
     </DockArea>
     <DockArea name="joint 4: theta and theta_d, rad">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="JointState_joint4/position_rad" color="#0072B2"/>
       <curve name="JointSetpoint_joint4/position_rad" color="#E69F00"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="error" containers="1">
   <Container>
    <DockSplitter orientation="-" count="4" sizes="0.250000;0.250000;0.250000;0.250000">
     <DockArea name="joint 1: tracking error theta - theta_d, rad">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="ControllerStatus_joint1/tracking_error_rad" color="#0072B2"/>
      </plot>
     </DockArea>
     <DockArea name="joint 2: tracking error theta - theta_d, rad">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="ControllerStatus_joint2/tracking_error_rad" color="#0072B2"/>
      </plot>
     </DockArea>
     <DockArea name="joint 3: tracking error theta - theta_d, rad">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="ControllerStatus_joint3/tracking_error_rad" color="#0072B2"/>
      </plot>
     </DockArea>
     <DockArea name="joint 4: tracking error theta - theta_d, rad">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="ControllerStatus_joint4/tracking_error_rad" color="#0072B2"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="voltage" containers="1">
   <Container>
    <DockSplitter orientation="-" count="4" sizes="0.250000;0.250000;0.250000;0.250000">
     <DockArea name="joint 1: command and applied voltage, V">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="JointCommand_joint1/voltage_v" color="#0072B2"/>
       <curve name="JointState_joint1/applied_voltage_v" color="#E69F00"/>
      </plot>
     </DockArea>
     <DockArea name="joint 2: command and applied voltage, V">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="JointCommand_joint2/voltage_v" color="#0072B2"/>
       <curve name="JointState_joint2/applied_voltage_v" color="#E69F00"/>
      </plot>
     </DockArea>
     <DockArea name="joint 3: command and applied voltage, V">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="JointCommand_joint3/voltage_v" color="#0072B2"/>
       <curve name="JointState_joint3/applied_voltage_v" color="#E69F00"/>
      </plot>
     </DockArea>
     <DockArea name="joint 4: command and applied voltage, V">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="JointCommand_joint4/voltage_v" color="#0072B2"/>
       <curve name="JointState_joint4/applied_voltage_v" color="#E69F00"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="adaptation" containers="1">
   <Container>
    <DockSplitter orientation="-" count="4" sizes="0.250000;0.250000;0.250000;0.250000">
     <DockArea name="joint 1: k1, k2, phi">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="ControllerStatus_joint1/k1" color="#0072B2"/>
       <curve name="ControllerStatus_joint1/k2" color="#E69F00"/>
       <curve name="ControllerStatus_joint1/phi" color="#009E73"/>
      </plot>
     </DockArea>
     <DockArea name="joint 2: k1, k2, phi">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="ControllerStatus_joint2/k1" color="#0072B2"/>
       <curve name="ControllerStatus_joint2/k2" color="#E69F00"/>
       <curve name="ControllerStatus_joint2/phi" color="#009E73"/>
      </plot>
     </DockArea>
     <DockArea name="joint 3: k1, k2, phi">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="ControllerStatus_joint3/k1" color="#0072B2"/>
       <curve name="ControllerStatus_joint3/k2" color="#E69F00"/>
       <curve name="ControllerStatus_joint3/phi" color="#009E73"/>
      </plot>
     </DockArea>
     <DockArea name="joint 4: k1, k2, phi">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="ControllerStatus_joint4/k1" color="#0072B2"/>
       <curve name="ControllerStatus_joint4/k2" color="#E69F00"/>
       <curve name="ControllerStatus_joint4/phi" color="#009E73"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="safety and gateway" containers="1">
   <Container>
    <DockSplitter orientation="-" count="4" sizes="0.250000;0.250000;0.250000;0.250000">
     <DockArea name="SafetyState: state (0 INIT .. 5 FAULT), stop category">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="SafetyState/state" color="#0072B2"/>
       <curve name="SafetyState/stop_category" color="#E69F00"/>
      </plot>
     </DockArea>
     <DockArea name="gateway: missed cycles">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="GatewayStatus/missed_cycles" color="#0072B2"/>
      </plot>
     </DockArea>
     <DockArea name="gateway: cycle jitter and cycle time max, ns">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="GatewayStatus/jitter_max_ns" color="#0072B2"/>
       <curve name="GatewayStatus/cycle_time_max_ns" color="#E69F00"/>
      </plot>
     </DockArea>
     <DockArea name="gateway: late commands per drive">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="-1"/>
       <limitY/>
       <curve name="GatewayStatus/drives_0_late_commands" color="#0072B2"/>
       <curve name="GatewayStatus/drives_1_late_commands" color="#E69F00"/>
       <curve name="GatewayStatus/drives_2_late_commands" color="#009E73"/>
       <curve name="GatewayStatus/drives_3_late_commands" color="#CC79A7"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <currentTabIndex index="0"/>
 </tabbed_widget>
 <use_relative_time_offset enabled="1"/>
 <Plugins>
  <plugin ID="DataLoad CSV">
   <parameters time_axis="time_s" delimiter="0"/>
  </plugin>
 </Plugins>
 <previouslyLoaded_Datafiles>
  <fileInfo filename="JointState_joint1.csv" prefix="JointState_joint1">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointState_joint2.csv" prefix="JointState_joint2">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointState_joint3.csv" prefix="JointState_joint3">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointState_joint4.csv" prefix="JointState_joint4">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointSetpoint_joint1.csv" prefix="JointSetpoint_joint1">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointSetpoint_joint2.csv" prefix="JointSetpoint_joint2">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointSetpoint_joint3.csv" prefix="JointSetpoint_joint3">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointSetpoint_joint4.csv" prefix="JointSetpoint_joint4">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointCommand_joint1.csv" prefix="JointCommand_joint1">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointCommand_joint2.csv" prefix="JointCommand_joint2">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointCommand_joint3.csv" prefix="JointCommand_joint3">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="JointCommand_joint4.csv" prefix="JointCommand_joint4">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="ControllerStatus_joint1.csv" prefix="ControllerStatus_joint1">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="ControllerStatus_joint2.csv" prefix="ControllerStatus_joint2">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="ControllerStatus_joint3.csv" prefix="ControllerStatus_joint3">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="ControllerStatus_joint4.csv" prefix="ControllerStatus_joint4">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="SafetyState.csv" prefix="SafetyState">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
  <fileInfo filename="GatewayStatus.csv" prefix="GatewayStatus">
   <plugin ID="DataLoad CSV">
    <parameters time_axis="time_s" delimiter="0"/>
   </plugin>
  </fileInfo>
 </previouslyLoaded_Datafiles>
 <customMathEquations/>
 <snippets/>
</root>
