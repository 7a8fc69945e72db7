<?xml version="1.0" encoding="UTF-8"?>
<!--
  nlbtc action schema for a vehicle in the marine FRD body frame (+x forward, +y right, +z down):
  the same actions as data/schema/robot.xml, only nlbtc_frame differs.
  LFs are frame-independent: "( move ( down lambda ( $0 ( 2 ) ) ) )" is <Move z="-2"/> under
  robot.xml (FLU) and <Move z="2"/> under this file. Use it with --schema examples/schemas/auv-frd.xml.

  Standard BT.CPP attributes:
    <Action ID="...">                 BT.CPP node ID written to the XML (compact tag <Move .../>)
    <input_port name="..." type="..." default="...">description</input_port>
      type: "double", "int", "std::string" (or "string"); default is written to the XML when the
      LF omits the parameter.
  nlbtc extensions (attributes Groot2 and BT.CPP ignore):
    nlbtc_lf="move"          on <Action>: the action's LF name (default: the ID in lower case)
    nlbtc_min_params="1"     on <Action>: at least this many parameters must be given (default 0)
    nlbtc_description="..."  on <Action>: what the action does
    nlbtc_lf="..."           on <input_port>: the parameter's LF name (default: the port name)
    nlbtc_required="true"    on <input_port>: the LF must give this parameter (default false)
    nlbtc_frame="FLU"        on <TreeNodesModel>: the body frame, "FLU" (default; ROS REP-103: +x forward,
                             +y left, +z up, +yaw turn left, +pitch nose down, +roll right side down) or
                             "FRD" (marine: +x forward, +y right, +z down, +yaw turn right, +pitch nose up)
    nlbtc_unit="m"           on a number <input_port>: its unit (m cm mm km ft in yd | deg rad); an LF number
                             given in another unit of the same kind ("2 ft") is converted to it. No nlbtc_unit:
                             the number is written as given.
    nlbtc_axis="x"           on a number <input_port>: the body axis it moves along (x y z roll pitch yaw).
                             The action then also takes the LF direction parameters of that axis (forward/back
                             on x, left/right on y, up/down on z, turn_left/turn_right on yaw, pitch_up/
                             pitch_down on pitch, roll_right/roll_left on roll); the frame decides their sign.

  Decision: clean.obj is optional with default "area", so "( clean )" means "clean the area".
-->
<root BTCPP_format="4">
  <TreeNodesModel nlbtc_frame="FRD">
    <Action ID="Move" nlbtc_lf="move" nlbtc_min_params="1" nlbtc_description="Move or rotate along one or more axes">
      <input_port name="x" type="double" nlbtc_unit="m" nlbtc_axis="x">metres along x</input_port>
      <input_port name="y" type="double" nlbtc_unit="m" nlbtc_axis="y">metres along y</input_port>
      <input_port name="z" type="double" nlbtc_unit="m" nlbtc_axis="z">metres along z (depth)</input_port>
      <input_port name="roll" type="double" nlbtc_unit="deg" nlbtc_axis="roll">degrees of roll</input_port>
      <input_port name="pitch" type="double" nlbtc_unit="deg" nlbtc_axis="pitch">degrees of pitch</input_port>
      <input_port name="yaw" type="double" nlbtc_unit="deg" nlbtc_axis="yaw">degrees of yaw</input_port>
    </Action>
    <Action ID="Flatten" nlbtc_lf="flatten" nlbtc_description="Level off at a depth">
      <input_port name="num" type="double" nlbtc_required="true">depth in metres</input_port>
    </Action>
    <Action ID="Say" nlbtc_lf="say" nlbtc_description="Speak a phrase">
      <input_port name="words" type="std::string" nlbtc_required="true">what to say</input_port>
    </Action>
    <Action ID="Clean" nlbtc_lf="clean" nlbtc_description="Clean an object or the area">
      <input_port name="obj" type="std::string" default="area">what to clean</input_port>
    </Action>
    <Action ID="Bring" nlbtc_lf="bring" nlbtc_description="Bring an object back">
      <input_port name="val" type="std::string" nlbtc_required="true">object to bring</input_port>
    </Action>
    <Action ID="Find" nlbtc_lf="find" nlbtc_description="Search for an object">
      <input_port name="val" type="std::string" nlbtc_required="true">object to find</input_port>
    </Action>
    <Action ID="Grab" nlbtc_lf="grab" nlbtc_description="Pick up an object">
      <input_port name="val" type="std::string" nlbtc_required="true">object to grab</input_port>
    </Action>
    <Action ID="Goal" nlbtc_lf="goal" nlbtc_description="Perform the goal task"/>
    <Action ID="Gate" nlbtc_lf="gate" nlbtc_description="Perform the gate task"/>
  </TreeNodesModel>
</root>
