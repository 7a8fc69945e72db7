<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="3" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Action ID="Say" words="gate &quot;A&quot; passed"/>
      <Action ID="Say" words="back\slash &amp; &lt;tag&gt; &apos;quote&apos;"/>
      <Action ID="Say" words="café 水中"/>
      <Action ID="Clean" obj=""/>
      <Action ID="Say" words="42"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Say">
      <input_port name="words" type="std::string">what to say</input_port>
    </Action>
    <Action ID="Clean">
      <input_port name="obj" type="std::string" default="area">what to clean</input_port>
    </Action>
  </TreeNodesModel>
</root>
