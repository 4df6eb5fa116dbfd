<?xml version="1.0" encoding="UTF-8"?>
<fcd-export>
    <timestep time="0.0">
        <vehicle id="ego" x="-54.05746501826454" y="1.75" angle="90.0" type="ego" speed="0.455215850931123" pos="20.942534981735463" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="49.9782120528365" y="-1.75" angle="90.0" type="aggressive" speed="10.140714463555488" pos="46.4782120528365" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-50.324376252285305" angle="180.0" type="aggressive" speed="0.030424736890345333" pos="46.824376252285305" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-56.6659755948848" angle="180.0" type="aggressive" speed="6.015634156967408" pos="53.1659755948848" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="30.863671568946458" y="-1.75" angle="90.0" type="aggressive" speed="7.190275473589918" pos="27.363671568946458" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="0.1">
        <vehicle id="ego" x="-54.00694343317142" y="1.75" angle="90.0" type="ego" speed="0.555215850931123" pos="20.993056566828578" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="51.02548349919205" y="-1.75" angle="90.0" type="aggressive" speed="10.472714463555489" pos="47.52548349919205" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-50.36331872597434" angle="180.0" type="aggressive" speed="0.3894247368903453" pos="46.86331872597434" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-57.29293901058154" angle="180.0" type="aggressive" speed="6.269634156967408" pos="53.79293901058154" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="31.62269911630545" y="-1.75" angle="90.0" type="aggressive" speed="7.5902754735899185" pos="28.12269911630545" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="0.2">
        <vehicle id="ego" x="-53.94642184807831" y="1.75" angle="90.0" type="ego" speed="0.655215850931123" pos="21.05357815192169" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="52.105954945547595" y="-1.75" angle="90.0" type="aggressive" speed="10.80471446355549" pos="48.605954945547595" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-50.43816119966337" angle="180.0" type="aggressive" speed="0.7484247368903453" pos="46.93816119966337" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-57.94530242627828" angle="180.0" type="aggressive" speed="6.5236341569674074" pos="54.44530242627828" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="32.421726663664444" y="-1.75" angle="90.0" type="aggressive" speed="7.990275473589919" pos="28.921726663664444" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="0.3">
        <vehicle id="ego" x="-53.8759002629852" y="1.75" angle="90.0" type="ego" speed="0.755215850931123" pos="21.124099737014802" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="53.21962639190315" y="-1.75" angle="90.0" type="aggressive" speed="11.13671446355549" pos="49.71962639190314" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-50.548903673352406" angle="180.0" type="aggressive" speed="1.1074247368903452" pos="47.048903673352406" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-58.62306584197502" angle="180.0" type="aggressive" speed="6.777634156967407" pos="55.12306584197502" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="33.26075421102344" y="-1.75" angle="90.0" type="aggressive" speed="8.390275473589918" pos="29.760754211023436" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="0.4">
        <vehicle id="ego" x="-53.79537867789209" y="1.75" angle="90.0" type="ego" speed="0.855215850931123" pos="21.20462132210791" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="54.36649783825869" y="-1.75" angle="90.0" type="aggressive" speed="11.468714463555491" pos="50.86649783825869" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-50.69554614704143" angle="180.0" type="aggressive" speed="1.4664247368903451" pos="47.19554614704144" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-59.32622925767176" angle="180.0" type="aggressive" speed="7.031634156967407" pos="55.82622925767176" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="34.139781758382426" y="-1.75" angle="90.0" type="aggressive" speed="8.790275473589919" pos="30.639781758382426" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="0.5">
        <vehicle id="ego" x="-53.704857092798974" y="1.75" angle="90.0" type="ego" speed="0.9552158509311229" pos="21.295142907201026" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="55.546569284614236" y="-1.75" angle="90.0" type="aggressive" speed="11.800714463555492" pos="52.046569284614236" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-50.87808862073047" angle="180.0" type="aggressive" speed="1.8254247368903451" pos="47.37808862073047" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-60.0547926733685" angle="180.0" type="aggressive" speed="7.285634156967406" pos="56.5547926733685" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="35.05880930574142" y="-1.75" angle="90.0" type="aggressive" speed="9.190275473589919" pos="31.55880930574142" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="0.6">
        <vehicle id="ego" x="-53.60433550770586" y="1.75" angle="90.0" type="ego" speed="1.055215850931123" pos="21.395664492294138" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="56.759840730969785" y="-1.75" angle="90.0" type="aggressive" speed="12.132714463555493" pos="53.259840730969785" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-51.09653109441951" angle="180.0" type="aggressive" speed="2.184424736890345" pos="47.59653109441951" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-60.80875608906524" angle="180.0" type="aggressive" speed="7.539634156967406" pos="57.30875608906524" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="36.01783685310041" y="-1.75" angle="90.0" type="aggressive" speed="9.59027547358992" pos="32.51783685310041" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="0.7">
        <vehicle id="ego" x="-53.49381392261275" y="1.75" angle="90.0" type="ego" speed="1.155215850931123" pos="21.506186077387248" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="58.006312177325334" y="-1.75" angle="90.0" type="aggressive" speed="12.464714463555493" pos="54.506312177325334" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-51.350873568108554" angle="180.0" type="aggressive" speed="2.543424736890345" pos="47.85087356810855" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-61.588119504761984" angle="180.0" type="aggressive" speed="7.793634156967405" pos="58.088119504761984" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="37.016864400459404" y="-1.75" angle="90.0" type="aggressive" speed="9.99027547358992" pos="33.516864400459404" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="0.8">
        <vehicle id="ego" x="-53.373292337519636" y="1.75" angle="90.0" type="ego" speed="1.255215850931123" pos="21.626707662480364" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="59.285983623680885" y="-1.75" angle="90.0" type="aggressive" speed="12.796714463555494" pos="55.785983623680885" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-51.64111604179758" angle="180.0" type="aggressive" speed="2.902424736890345" pos="48.14111604179758" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-62.392882920458725" angle="180.0" type="aggressive" speed="8.047634156967405" pos="58.892882920458725" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="38.055891947818395" y="-1.75" angle="90.0" type="aggressive" speed="10.39027547358992" pos="34.555891947818395" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="0.9">
        <vehicle id="ego" x="-53.24277075242652" y="1.75" angle="90.0" type="ego" speed="1.3552158509311232" pos="21.757229247573477" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="60.598855070036436" y="-1.75" angle="90.0" type="aggressive" speed="13.128714463555495" pos="57.098855070036436" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-51.96725851548661" angle="180.0" type="aggressive" speed="3.261424736890345" pos="48.46725851548661" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-63.22304633615546" angle="180.0" type="aggressive" speed="8.301634156967404" pos="59.72304633615546" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="39.134919495177385" y="-1.75" angle="90.0" type="aggressive" speed="10.79027547358992" pos="35.634919495177385" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.0">
        <vehicle id="ego" x="-53.10224916733341" y="1.75" angle="90.0" type="ego" speed="1.4552158509311233" pos="21.89775083266659" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="61.932055070036434" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="58.432055070036434" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-52.32930098917565" angle="180.0" type="aggressive" speed="3.620424736890345" pos="48.82930098917565" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-64.07860975185221" angle="180.0" type="aggressive" speed="8.555634156967404" pos="60.578609751852206" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="40.253947042536375" y="-1.75" angle="90.0" type="aggressive" speed="11.19027547358992" pos="36.753947042536375" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.1">
        <vehicle id="ego" x="-52.9517275822403" y="1.75" angle="90.0" type="ego" speed="1.5552158509311234" pos="22.048272417759698" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="63.26525507003643" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="59.76525507003643" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-52.727243462864685" angle="180.0" type="aggressive" speed="3.979424736890345" pos="49.227243462864685" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-64.95957316754894" angle="180.0" type="aggressive" speed="8.809634156967403" pos="61.459573167548946" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="41.41297458989537" y="-1.75" angle="90.0" type="aggressive" speed="11.590275473589921" pos="37.91297458989537" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.2">
        <vehicle id="ego" x="-52.79120599714719" y="1.75" angle="90.0" type="ego" speed="1.6552158509311234" pos="22.208794002852812" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="64.59845507003644" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="61.09845507003643" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-53.16108593655372" angle="180.0" type="aggressive" speed="4.338424736890345" pos="49.66108593655372" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-65.86593658324568" angle="180.0" type="aggressive" speed="9.063634156967403" pos="62.365936583245684" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="42.612002137254365" y="-1.75" angle="90.0" type="aggressive" speed="11.990275473589922" pos="39.112002137254365" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.3">
        <vehicle id="ego" x="-52.620684412054075" y="1.75" angle="90.0" type="ego" speed="1.7552158509311235" pos="22.379315587945925" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="65.93165507003643" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="62.43165507003643" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-53.63082841024275" angle="180.0" type="aggressive" speed="4.697424736890345" pos="50.13082841024275" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-66.79769999894242" angle="180.0" type="aggressive" speed="9.317634156967403" pos="63.29769999894243" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="43.85102968461336" y="-1.75" angle="90.0" type="aggressive" speed="12.390275473589922" pos="40.35102968461336" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.4">
        <vehicle id="ego" x="-52.440162826960965" y="1.75" angle="90.0" type="ego" speed="1.8552158509311236" pos="22.559837173039035" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="67.26485507003643" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="63.764855070036425" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-54.136470883931786" angle="180.0" type="aggressive" speed="5.056424736890345" pos="50.636470883931786" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-67.75486341463916" angle="180.0" type="aggressive" speed="9.571634156967402" pos="64.25486341463916" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="45.13005723197235" y="-1.75" angle="90.0" type="aggressive" speed="12.790275473589922" pos="41.63005723197235" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.5">
        <vehicle id="ego" x="-52.24964124186785" y="1.75" angle="90.0" type="ego" speed="1.9552158509311237" pos="22.75035875813215" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="68.59805507003642" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="65.09805507003642" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-54.67801335762082" angle="180.0" type="aggressive" speed="5.415424736890345" pos="51.17801335762082" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-68.7374268303359" angle="180.0" type="aggressive" speed="9.825634156967402" pos="65.2374268303359" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="46.449084779331336" y="-1.75" angle="90.0" type="aggressive" speed="13.190275473589923" pos="42.94908477933134" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.6">
        <vehicle id="ego" x="-52.049119656774735" y="1.75" angle="90.0" type="ego" speed="2.055215850931124" pos="22.950880343225265" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="69.93125507003643" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="66.43125507003643" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-55.25545583130985" angle="180.0" type="aggressive" speed="5.774424736890345" pos="51.75545583130985" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-69.74539024603264" angle="180.0" type="aggressive" speed="10.079634156967401" pos="66.24539024603264" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="47.78228477933134" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="44.28228477933134" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.7">
        <vehicle id="ego" x="-51.83859807168162" y="1.75" angle="90.0" type="ego" speed="2.155215850931124" pos="23.161401928318377" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="71.26445507003643" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="67.76445507003643" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-55.86879830499889" angle="180.0" type="aggressive" speed="6.133424736890345" pos="52.36879830499889" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-70.77875366172938" angle="180.0" type="aggressive" speed="10.3336341569674" pos="67.27875366172938" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="49.11548477933135" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="45.61548477933134" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.8">
        <vehicle id="ego" x="-51.618076486588514" y="1.75" angle="90.0" type="ego" speed="2.255215850931124" pos="23.381923513411486" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="72.59765507003644" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="69.09765507003644" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-56.51804077868793" angle="180.0" type="aggressive" speed="6.492424736890345" pos="53.018040778687926" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-71.83751707742613" angle="180.0" type="aggressive" speed="10.5876341569674" pos="68.33751707742613" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="50.44868477933134" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="46.94868477933134" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="1.9">
        <vehicle id="ego" x="-51.3875549014954" y="1.75" angle="90.0" type="ego" speed="2.355215850931124" pos="23.6124450985046" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc0" x="73.93085507003644" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="70.43085507003644" lane="C2E_0" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-57.20318325237696" angle="180.0" type="aggressive" speed="6.851424736890345" pos="53.70318325237696" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-72.92168049312286" angle="180.0" type="aggressive" speed="10.8416341569674" pos="69.42168049312286" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="51.781884779331335" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="48.281884779331335" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.0">
        <vehicle id="ego" x="-51.147033316402286" y="1.75" angle="90.0" type="ego" speed="2.455215850931124" pos="23.852966683597714" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-57.92422572606599" angle="180.0" type="aggressive" speed="7.210424736890345" pos="54.42422572606599" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc2" x="-1.75" y="-74.0312439088196" angle="180.0" type="aggressive" speed="11.0956341569674" pos="70.5312439088196" lane="C2S_0" slope="0.00"/>
        <vehicle id="npc3" x="53.11508477933133" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="49.61508477933133" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.1">
        <vehicle id="ego" x="-50.896511731309175" y="1.75" angle="90.0" type="ego" speed="2.5552158509311242" pos="24.103488268690825" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-58.68116819975503" angle="180.0" type="aggressive" speed="7.569424736890345" pos="55.18116819975503" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="54.44828477933133" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="50.94828477933133" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.2">
        <vehicle id="ego" x="-50.635990146216066" y="1.75" angle="90.0" type="ego" speed="2.6552158509311243" pos="24.364009853783934" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-59.47401067344406" angle="180.0" type="aggressive" speed="7.928424736890345" pos="55.97401067344406" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="55.78148477933133" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="52.28148477933133" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.3">
        <vehicle id="ego" x="-50.36546856112295" y="1.75" angle="90.0" type="ego" speed="2.7552158509311244" pos="24.634531438877048" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-60.302753147133096" angle="180.0" type="aggressive" speed="8.287424736890344" pos="56.802753147133096" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="57.11468477933133" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="53.61468477933133" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.4">
        <vehicle id="ego" x="-50.08494697602984" y="1.75" angle="90.0" type="ego" speed="2.8552158509311245" pos="24.91505302397016" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-61.167395620822134" angle="180.0" type="aggressive" speed="8.646424736890344" pos="57.66739562082213" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="58.447884779331325" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="54.947884779331325" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.5">
        <vehicle id="ego" x="-49.79442539093673" y="1.75" angle="90.0" type="ego" speed="2.9552158509311246" pos="25.20557460906327" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-62.06793809451117" angle="180.0" type="aggressive" speed="9.005424736890344" pos="58.56793809451116" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="59.78108477933132" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="56.28108477933132" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.6">
        <vehicle id="ego" x="-49.493903805843615" y="1.75" angle="90.0" type="ego" speed="3.0552158509311247" pos="25.506096194156385" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-63.004380568200204" angle="180.0" type="aggressive" speed="9.364424736890344" pos="59.5043805682002" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="61.114284779331314" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="57.61428477933132" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.7">
        <vehicle id="ego" x="-49.1833822207505" y="1.75" angle="90.0" type="ego" speed="3.1552158509311248" pos="25.816617779249498" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-63.97672304188924" angle="180.0" type="aggressive" speed="9.723424736890344" pos="60.47672304188923" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="62.44748477933132" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="58.94748477933132" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.8">
        <vehicle id="ego" x="-48.86286063565739" y="1.75" angle="90.0" type="ego" speed="3.255215850931125" pos="26.13713936434261" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-64.98496551557827" angle="180.0" type="aggressive" speed="10.082424736890344" pos="61.48496551557827" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="63.780684779331324" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="60.28068477933132" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="2.9">
        <vehicle id="ego" x="-48.53233905056428" y="1.75" angle="90.0" type="ego" speed="3.355215850931125" pos="26.467660949435718" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-66.0291079892673" angle="180.0" type="aggressive" speed="10.441424736890344" pos="62.5291079892673" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="65.11388477933131" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="61.613884779331315" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="3.0">
        <vehicle id="ego" x="-48.19181746547117" y="1.75" angle="90.0" type="ego" speed="3.455215850931125" pos="26.808182534528832" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-67.10915046295634" angle="180.0" type="aggressive" speed="10.800424736890344" pos="63.609150462956336" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="66.4470847793313" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="62.94708477933131" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="3.1">
        <vehicle id="ego" x="-47.841295880378055" y="1.75" angle="90.0" type="ego" speed="3.555215850931125" pos="27.158704119621945" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-68.22509293664537" angle="180.0" type="aggressive" speed="11.159424736890344" pos="64.72509293664537" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="67.78028477933131" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="64.28028477933131" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="3.2">
        <vehicle id="ego" x="-47.480774295284945" y="1.75" angle="90.0" type="ego" speed="3.655215850931125" pos="27.519225704715055" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-69.3769354103344" angle="180.0" type="aggressive" speed="11.518424736890344" pos="65.8769354103344" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="69.11348477933132" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="65.61348477933132" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="3.3">
        <vehicle id="ego" x="-47.11025271019183" y="1.75" angle="90.0" type="ego" speed="3.7552158509311253" pos="27.88974728980817" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-70.56467788402342" angle="180.0" type="aggressive" speed="11.877424736890344" pos="67.06467788402342" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="70.44668477933132" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="66.94668477933132" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="3.4">
        <vehicle id="ego" x="-46.729731125098716" y="1.75" angle="90.0" type="ego" speed="3.8552158509311254" pos="28.270268874901284" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-71.78832035771246" angle="180.0" type="aggressive" speed="12.236424736890344" pos="68.28832035771246" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="71.77988477933133" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="68.27988477933133" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="3.5">
        <vehicle id="ego" x="-46.339209540005605" y="1.75" angle="90.0" type="ego" speed="3.9552158509311255" pos="28.66079045999439" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-73.0478628314015" angle="180.0" type="aggressive" speed="12.595424736890344" pos="69.5478628314015" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="73.11308477933133" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="69.61308477933133" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="3.6">
        <vehicle id="ego" x="-45.938687954912496" y="1.75" angle="90.0" type="ego" speed="4.055215850931125" pos="29.061312045087508" lane="W2C_1" slope="0.00"/>
        <vehicle id="npc1" x="1.75" y="-74.34330530509054" angle="180.0" type="aggressive" speed="12.954424736890344" pos="70.84330530509054" lane="C2S_1" slope="0.00"/>
        <vehicle id="npc3" x="74.44628477933134" y="-1.75" angle="90.0" type="aggressive" speed="13.331999999999999" pos="70.94628477933134" lane="C2E_0" slope="0.00"/>
    </timestep>
    <timestep time="3.7">
        <vehicle id="ego" x="-45.52816636981938" y="1.75" angle="90.0" type="ego" speed="4.155215850931125" pos="29.47183363018062" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="3.8">
        <vehicle id="ego" x="-45.10764478472627" y="1.75" angle="90.0" type="ego" speed="4.255215850931124" pos="29.892355215273728" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="3.9">
        <vehicle id="ego" x="-44.67712319963316" y="1.75" angle="90.0" type="ego" speed="4.355215850931124" pos="30.322876800366842" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.0">
        <vehicle id="ego" x="-44.23660161454004" y="1.75" angle="90.0" type="ego" speed="4.455215850931124" pos="30.763398385459958" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.1">
        <vehicle id="ego" x="-43.78608002944693" y="1.75" angle="90.0" type="ego" speed="4.555215850931123" pos="31.21391997055307" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.2">
        <vehicle id="ego" x="-43.32555844435382" y="1.75" angle="90.0" type="ego" speed="4.655215850931123" pos="31.674441555646187" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.3">
        <vehicle id="ego" x="-42.85503685926071" y="1.75" angle="90.0" type="ego" speed="4.755215850931123" pos="32.14496314073929" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.4">
        <vehicle id="ego" x="-42.37451527416759" y="1.75" angle="90.0" type="ego" speed="4.855215850931122" pos="32.62548472583241" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.5">
        <vehicle id="ego" x="-41.88399368907448" y="1.75" angle="90.0" type="ego" speed="4.955215850931122" pos="33.11600631092552" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.6">
        <vehicle id="ego" x="-41.38347210398137" y="1.75" angle="90.0" type="ego" speed="5.055215850931122" pos="33.61652789601863" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.7">
        <vehicle id="ego" x="-40.87295051888826" y="1.75" angle="90.0" type="ego" speed="5.155215850931121" pos="34.12704948111174" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.8">
        <vehicle id="ego" x="-40.352428933795146" y="1.75" angle="90.0" type="ego" speed="5.255215850931121" pos="34.647571066204854" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="4.9">
        <vehicle id="ego" x="-39.821907348702034" y="1.75" angle="90.0" type="ego" speed="5.3552158509311205" pos="35.178092651297966" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.0">
        <vehicle id="ego" x="-39.281385763608924" y="1.75" angle="90.0" type="ego" speed="5.45521585093112" pos="35.718614236391076" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.1">
        <vehicle id="ego" x="-38.73086417851581" y="1.75" angle="90.0" type="ego" speed="5.55521585093112" pos="36.26913582148419" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.2">
        <vehicle id="ego" x="-38.170342593422696" y="1.75" angle="90.0" type="ego" speed="5.6552158509311194" pos="36.829657406577304" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.3">
        <vehicle id="ego" x="-37.599821008329585" y="1.75" angle="90.0" type="ego" speed="5.755215850931119" pos="37.400178991670415" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.4">
        <vehicle id="ego" x="-37.019299423236475" y="1.75" angle="90.0" type="ego" speed="5.855215850931119" pos="37.980700576763525" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.5">
        <vehicle id="ego" x="-36.42877783814336" y="1.75" angle="90.0" type="ego" speed="5.955215850931118" pos="38.57122216185664" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.6">
        <vehicle id="ego" x="-35.82825625305025" y="1.75" angle="90.0" type="ego" speed="6.055215850931118" pos="39.17174374694975" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.7">
        <vehicle id="ego" x="-35.21773466795714" y="1.75" angle="90.0" type="ego" speed="6.155215850931118" pos="39.78226533204286" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.8">
        <vehicle id="ego" x="-34.59721308286403" y="1.75" angle="90.0" type="ego" speed="6.255215850931117" pos="40.40278691713597" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="5.9">
        <vehicle id="ego" x="-33.96669149777092" y="1.75" angle="90.0" type="ego" speed="6.355215850931117" pos="41.03330850222908" lane="W2C_1" slope="0.00"/>
    </timestep>
    <timestep time="6.0">
        <vehicle id="ego" x="-33.326169912677805" y="1.75" angle="90.0" type="ego" speed="6.455215850931117" pos="41.673830087322195" lane="W2C_1" slope="0.00"/>
    </timestep>
</fcd-export>
