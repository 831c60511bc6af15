<?xml version="1.0"?>
<!-- The thumb_tip link is never closed: not well-formed XML. -->
<robot name="malformed">
  <link name="palm"/>
  <link name="thumb_tip">
</robot>
