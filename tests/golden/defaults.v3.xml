<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="3" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Action ID="Clean" obj="area"/>
      <Action ID="Clean" obj="hull"/>
      <Action ID="Clean" obj="{s0}"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Clean">
      <input_port name="obj" type="std::string" default="area">what to clean</input_port>
    </Action>
  </TreeNodesModel>
</root>
