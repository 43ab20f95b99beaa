<?xml version="1.0"?>
<opencv_storage>
<frame_count>3</frame_count>
<J4_poses>
  <_ type_id="opencv-matrix">
    <rows>4</rows>
    <cols>4</cols>
    <dt>d</dt>
    <data>1.2034049588501983e-01 -7.2079409870389188e-01 6.8262290638667533e-01</data></_>
  <_ type_id="opencv-matrix">
    <rows>4</rows>
    <cols>4</cols>
    <dt>d</dt>
    <data>1.2034833607982054e-01 -7.2064964674978449e-01 6.8277402165154855e-01</data></_>
  <_ type_id="opencv-matrix">
    <rows>4</rows>
    <cols>4</cols>
    <dt>d</dt>
    <data>1.2050031975045739e-01 -7.2065032722432698e-01 6.8274649674056043e-01</data></_></J4_poses>
<J5_poses>
  <_ type_id="opencv-matrix">
    <rows>4</rows>
    <cols>4</cols>
    <dt>d</dt>
    <data>-6.8262290638667555e-01 -1.8123797157901422e-01 7.0793980346787466e-01</data></_>
  <_ type_id="opencv-matrix">
    <rows>4</rows>
    <cols>4</cols>
    <dt>d</dt>
    <data>-6.8277402165154877e-01 -1.8117241929457584e-01 7.0781084326585497e-01</data></_>
  <_ type_id="opencv-matrix">
    <rows>4</rows>
    <cols>4</cols>
    <dt>d</dt>
    <data>-6.8274649674056076e-01 -1.8113039585127028e-01 7.0784814818381347e-01</data></_></J5_poses>
<bHe_poses>
  <_ type_id="opencv-matrix">
    <rows>4</rows>
    <cols>4</cols>
    <dt>d</dt>
    <data>-7.0793980346787477e-01 -5.8988401222232534e-01 3.8840454012583170e-01</data></_>
  <_ type_id="opencv-matrix">
    <rows>4</rows>
    <cols>4</cols>
    <dt>d</dt>
    <data>-7.0781084326585542e-01 -5.9004811682861835e-01 3.8839030624138965e-01</data></_>
  <_ type_id="opencv-matrix">
    <rows>4</rows>
    <cols>4</cols>
    <dt>d</dt>
    <data>-7.0784814818381347e-01 -5.9011893816265604e-01 3.8821468021511646e-01</data></_></bHe_poses>
<jaws>-3.45962733e-01 -3.45962733e-01 -3.45962733e-01</jaws>
</opencv_storage>
