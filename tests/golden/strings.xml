<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Say words="gate &quot;A&quot; passed"/>
      <Say words="back\slash &amp; &lt;tag&gt; &apos;quote&apos;"/>
      <Say words="café 水中"/>
      <Clean obj=""/>
      <Say words="42"/>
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
