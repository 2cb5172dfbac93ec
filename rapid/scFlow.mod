MODULE scFlow(SYSMODULE, NOSTEPIN)
    ! Copyright (c) 2026 the SphereCal contributors; MIT licence (LICENSE in the repository).
    !
    ! SphereCal scFlow: the whole work-object calibration from one entry routine. An optional
    ! TCP calibration (TcpCalib), then each reference sphere of the fixture found near its CAD
    ! place (scLocate), probed (scProbe) and fitted (SphereFit), the work object corrected
    ! (WobjCalib), the correction verified on a sphere probed in a scratch work object that
    ! holds the corrected frame, and only then shown to the operator, who accepts or rejects
    ! it. One CSV log per run on HOME: (docs/log-format.md). Needs LinAlgQR, SphereFit,
    ! scProbe, TcpCalib, scLocate and WobjCalib.
    !
    ! Public:
    !   scCalibrate Tool, ToolBackup, WObj, WObjBackup, Nominal, Count, Teach, Result
    !       [\TcpStart] [\TcpCup] [\Soft] | [\ZeroForce] | [\Contact] [\VerifyAt] [\Points]
    !       [\ContactRadius] [\Settle] [\MaxErr] [\MeanErr] [\MaxVerify] [\OFrame] [\LogDir]
    !       [\Fits] [\LogFile] [\LocSoftness]
    !   scFlowBookErrors   books ERR_SC_VERIFY and the errors of every module it calls
    !   RECORD scflowres   tcpDone, tcp, tcpMaxErr, spheres, wobj, verifyCentre, verifyErr,
    !                      cycleTime, logFile
    !   CONST SC_VERSION (the library's version), SC_FLOW_MAXVERIFY, SC_FLOW_POINTS,
    !       SC_FLOW_TCPPOSES, SC_FLOW_TCPMAXERR, SC_FLOW_LIFT, SC_FLOW_LOGDIR
    !   RECORD scflowargs is internal (the resolved arguments), not part of the API.
    !
    ! Transaction: Tool, ToolBackup, WObj and WObjBackup are written only at the end, after
    ! every check passed and the operator accepted the work object (and, with \TcpStart, the
    ! TCP before it): the spheres are probed with a scratch copy of the tool that holds the
    ! accepted TCP. Tool is written right after WObj, nothing that can fail in between; an
    ! error or an abort (UNDO) after the dialog began sets all four back to their values
    ! before it. A run that fails or is aborted leaves all four as they were.
    !
    ! Safety: the robot starts where it stands and moves stiff, straight up or down to a
    ! horizontal travel plane SC_FLOW_LIFT above the highest sphere reference (and TcpStart),
    ! along it, and straight down to each sphere (Teach's orientation: tool z down); soft servo
    ! is on only inside the called routines, which switch it off on every exit path.
    !
    ! Errors RAISEd to the caller (see docs/api.md, scCalibrate); the log gets the error's name
    ! and the phase as its last line and is closed:
    !   ERR_SC_VERIFY     the verification sphere, probed in the corrected work object, lies
    !                     more than MaxVerify from VerifyAt (nothing shown or written)
    !   ERR_SC_BADARG     (LinAlgQR) an argument out of range, before any motion: Points not
    !                     an integer 4..SC_PRB_MAXPTS, Count not an integer 1..Dim(Nominal),
    !                     ContactRadius or MaxVerify <= 0, Teach's tool z not down, Fits
    !                     shorter than Count, LogDir too long, WObj held by the robot or moved
    !                     by a unit (robhold TRUE, ufprog FALSE or ufmec not "")
    !   ERR_SC_REJECTED   (LinAlgQR) the operator answered Cancel to the TCP or work object
    !   Every error of the called routines passes on unchanged: scWobjCheckNominal and
    !   scWobjCorrect (ERR_SC_COLLINEAR, ERR_SC_MISMATCH, ERR_SC_WOBJRESID, ...), scLocateSphere
    !   and ProbeSphere (ERR_SC_NOCONTACT: a sphere missing, ...), scFitSphere, the TCP
    !   calibration, the motion instructions and the files (ERR_FILEOPEN: no log, no motion).
    !   A failed correction is explained first: the log's corr,fail or corr,pair line and
    !   "Check sphere ..." on the pendant (docs/log-format.md).

    ! The library's version (pyproject.toml's; tests/rapid_lib/test_flow.py keeps them equal).
    CONST string SC_VERSION := "0.1.0";
    ! Default \MaxVerify, mm: the correction's goal at the program's targets (0.1 mm) plus the
    ! 95 % spread of one probed centre (0.21 mm; docs/api.md, scCalibrate, Verification),
    ! added linearly and rounded down to 0.3.
    CONST num SC_FLOW_MAXVERIFY := 0.3;
    ! Default \Points: touches per sphere (docs/probing.md measures the modes with 8).
    CONST num SC_FLOW_POINTS := 8;
    ! Poses of the TCP calibration (TcpCalib's recommendation), and the largest TCP residual
    ! scTcpApply accepts, mm (TcpCalib's example's; tests/rapid_lib/test_tcpcalib.py bounds
    ! the cup's largest residual in the thesis cell by it).
    CONST num SC_FLOW_TCPPOSES := 12;
    CONST num SC_FLOW_TCPMAXERR := 0.3;
    ! The travel plane above the highest sphere reference, mm: clear of the locating touches
    ! (Reach + air gap, 35 mm by default) and of every post (below its sphere).
    CONST num SC_FLOW_LIFT := 50;
    ! Default \LogDir: the log directory under HOME:.
    CONST string SC_FLOW_LOGDIR := "SphereCal";
    ! Default \ContactRadius: ProbeSphere's (10 mm sphere + 5 mm probe).
    LOCAL CONST num DEFAULT_RC := 15;
    ! Longest \LogDir, characters: the file name must stay under 80 characters.
    LOCAL CONST num MAXDIRLEN := 40;
    ! Tool z of Teach at most about 8 deg from straight down (world -z).
    LOCAL CONST num DOWN_COS := 0.99;
    ! Stiff travel speed, as ProbeSphere's default \Travel.
    LOCAL CONST speeddata TRAVEL := [100, 100, 200, 15];
    ! Version of the log layout (docs/log-format.md).
    LOCAL CONST num LOG_FORMAT := 2;
    ! The probing modes (scflowargs.mode)
    LOCAL CONST num MODE_SOFT := 0;
    LOCAL CONST num MODE_ZEROFORCE := 1;
    LOCAL CONST num MODE_CONTACT := 2;

    VAR errnum ERR_SC_VERIFY := -1;

    ! Scratch data of one call, written before it is read: the tool the spheres are probed
    ! with (the caller's, with the accepted TCP), the backup scTcpApply fills, and the work
    ! object holding the corrected frame for the verification.
    LOCAL PERS tooldata flowTool := [TRUE, [[0, 0, 0], [1, 0, 0, 0]],
        [1, [0, 0, 1], [1, 0, 0, 0], 0, 0, 0]];
    LOCAL PERS tooldata flowToolOld := [TRUE, [[0, 0, 0], [1, 0, 0, 0]],
        [1, [0, 0, 1], [1, 0, 0, 0], 0, 0, 0]];
    LOCAL PERS wobjdata flowWobj := [FALSE, TRUE, "", [[0, 0, 0], [1, 0, 0, 0]],
        [[0, 0, 0], [1, 0, 0, 0]]];

    RECORD scflowres
        ! TRUE: the TCP was calibrated (and written into Tool with the work object)
        bool tcpDone;
        ! the TCP the spheres were probed with (flange frame), mm
        pos tcp;
        ! largest residual of the TCP calibration, mm; -1 without one
        num tcpMaxErr;
        ! reference spheres probed and fitted
        num spheres;
        ! the work-object correction (WobjCalib)
        scwobjres wobj;
        ! the verification sphere's centre measured in the corrected work object, mm
        pos verifyCentre;
        ! |verifyCentre - VerifyAt|, mm
        num verifyErr;
        ! the run without the operator's answers, s
        num cycleTime;
        ! the log, e.g. "HOME:/SphereCal/SC_20260101_080000.csv"
        string logFile;
    ENDRECORD

    ! scCalibrate's arguments after their defaults (docs/api.md, scCalibrate).
    RECORD scflowargs
        num rc;
        num points;
        num mode;
        num maxVerify;
        pos verifyAt;
        num zTravel;
        ! 0: VerifyAt is no reference sphere; i: it is Nominal{i} (within SC_WOBJ_MATCHTOL)
        num verifyOf;
    ENDRECORD

    ! Book ERR_SC_VERIFY and the errors of the modules scCalibrate calls when still -1
    ! (docs/rapid-assumptions.md, u).
    PROC scFlowBookErrors()
        IF ERR_SC_VERIFY = -1 BookErrNo ERR_SC_VERIFY;
        scTcpBookErrors;
        scLocBookErrors;
        scWobjBookErrors;
    ENDPROC

    ! The whole calibration (docs/api.md, scCalibrate): Nominal{1..Count} the CAD centres of
    ! the reference spheres in WObj's object frame; Teach a taught robtarget giving the tool
    ! orientation (z down) and configuration; Result gets the outcome, on an error it is left
    ! as it was; \LogFile gets the log's name as soon as it is open (also for an error).
    PROC scCalibrate(PERS tooldata Tool, PERS tooldata ToolBackup, PERS wobjdata WObj,
        PERS wobjdata WObjBackup, pos Nominal{*}, num Count, robtarget Teach,
        INOUT scflowres Result \robtarget TcpStart \switch TcpCup \switch Soft
        | switch ZeroForce | VAR signaldi Contact \pos VerifyAt \num Points
        \num ContactRadius \num Settle \num MaxErr \num MeanErr \num MaxVerify
        \switch OFrame \string LogDir \INOUT scsphfit Fits{*} \INOUT string LogFile
        \num LocSoftness)
        VAR iodev log;
        ! TRUE while the log is open
        VAR bool bLog := FALSE;
        ! what the run is doing, for the log's error line
        VAR string phase := "log";
        VAR scflowargs arg;
        VAR scflowres res;
        ! the TCP's 1-sigma per world axis, common to every measured centre
        VAR pos sigmaTcp := [0, 0, 0];
        VAR clock clk;
        ! Tool, ToolBackup, WObj, WObjBackup before the work object's dialog, and TRUE from
        ! then until the run is complete: the error and abort paths set all four back
        VAR tooldata keepTool{2};
        VAR wobjdata keepWobj{2};
        VAR bool bApplying := FALSE;

        scFlowBookErrors;
        ClkReset clk;
        ClkStart clk;
        OpenLog log, bLog, res.logFile \LogDir?LogDir;
        IF Present(LogFile) LogFile := res.logFile;
        LogHeader log, Tool, WObj, Teach;
        phase := "arguments";
        ResolveArgs arg, WObj, Nominal, Count, Teach \TcpStart?TcpStart \Soft?Soft
            \Contact?Contact \VerifyAt?VerifyAt \Points?Points \ContactRadius?ContactRadius
            \MaxVerify?MaxVerify;
        IF Present(Fits) THEN
            IF Count > Dim(Fits, 1) RAISE ERR_SC_BADARG;
        ENDIF
        scWobjCheckNominal Nominal, Count;
        LogArgs log, arg, Nominal, Count \TcpStart?TcpStart \TcpCup?TcpCup \MaxErr?MaxErr
            \MeanErr?MeanErr \OFrame?OFrame;
        flowTool := Tool;
        res.tcpDone := FALSE;
        res.tcp := Tool.tframe.trans;
        res.tcpMaxErr := -1;
        IF Present(TcpStart) THEN
            phase := "tcp";
            CalibrateTcp TcpStart, Teach, arg, log, clk, res, sigmaTcp \TcpCup?TcpCup
                \Settle?Settle;
        ENDIF
        phase := "spheres";
        MeasureAll WObj, Nominal, Count, Teach, arg, log, sigmaTcp, phase, res \Contact?Contact
            \Settle?Settle \MaxErr?MaxErr \MeanErr?MeanErr \OFrame?OFrame \Fits?Fits
            \LocSoftness?LocSoftness;
        phase := "verification";
        Verify WObj, Teach, arg, log, res \Contact?Contact \Settle?Settle
            \LocSoftness?LocSoftness;
        Lift arg.zTravel;
        phase := "acceptance";
        ClkStop clk;
        keepTool := [Tool, ToolBackup];
        keepWobj := [WObj, WObjBackup];
        bApplying := TRUE;
        Accept Tool, ToolBackup, WObj, WObjBackup, log, clk, res;
        Close log;
        bLog := FALSE;
        bApplying := FALSE;
        Result := res;
    ERROR
        ! the log gets the error and the step and is closed; Tool and WObj are as they were
        ! (set back if the dialog had begun) and soft servo is off (the called routines
        ! switch it off on every exit); the error goes on
        IF bApplying RollBack Tool, ToolBackup, WObj, WObjBackup, keepTool, keepWobj, log, bLog;
        CloseOnError log, bLog, phase, ERRNO;
        RAISE;
    UNDO
        ! aborted (PP moved): the four set back if the dialog had begun, the log's abort line
        IF bApplying RollBack Tool, ToolBackup, WObj, WObjBackup, keepTool, keepWobj, log, bLog;
        IF bLog THEN
            Write log, "end,ABORT," + phase;
            Close log;
        ENDIF
    ENDPROC

    ! Tool, ToolBackup, WObj and WObjBackup set back to their values before the work object's
    ! dialog (Keep), and a restore line in the log while it is open.
    LOCAL PROC RollBack(PERS tooldata Tool, PERS tooldata ToolBackup, PERS wobjdata WObj,
        PERS wobjdata WObjBackup, tooldata KeepTool{*}, wobjdata KeepWobj{*}, VAR iodev Log,
        bool IsOpen)
        Tool := KeepTool{1};
        ToolBackup := KeepTool{2};
        WObj := KeepWobj{1};
        WObjBackup := KeepWobj{2};
        IF IsOpen Write Log, "restore,tool,wobj";
    ENDPROC

    ! The operator's answer to the correction (scWobjApply: OK writes WObj and WObjBackup,
    ! Cancel raises ERR_SC_REJECTED); at once the accepted TCP into Tool (ToolBackup first),
    ! nothing that can fail in between; then the summary on the pendant and the log's end.
    LOCAL PROC Accept(PERS tooldata Tool, PERS tooldata ToolBackup, PERS wobjdata WObj,
        PERS wobjdata WObjBackup, VAR iodev Log, VAR clock Clk, INOUT scflowres Res)
        IF Res.tcpDone TPWrite "OK also writes the TCP";
        scWobjApply Res.wobj, WObj, WObjBackup;
        IF Res.tcpDone THEN
            ToolBackup := Tool;
            Tool.tframe.trans := Res.tcp;
        ENDIF
        Write Log, "answer,wobj,OK";
        Res.cycleTime := ClkRead(Clk);
        Report Res;
        Write Log, "end,OK," + NumToStr(Res.cycleTime, 1);
    ENDPROC

    ! scCalibrate's arguments with their defaults, checked (ERR_SC_BADARG) before any motion;
    ! zTravel: the travel plane, SC_FLOW_LIFT above the highest reference and TcpStart.
    LOCAL PROC ResolveArgs(INOUT scflowargs arg, PERS wobjdata WObj, pos Nominal{*},
        num Count, robtarget Teach \robtarget TcpStart \switch Soft \VAR signaldi Contact
        \pos VerifyAt \num Points \num ContactRadius \num MaxVerify)
        VAR robtarget pRef;
        VAR pos axis;

        arg := [DEFAULT_RC, SC_FLOW_POINTS, MODE_ZEROFORCE, SC_FLOW_MAXVERIFY, Nominal{1}, 0, 1];
        ! a work object the flow can place in world before any motion: fixed, programmed
        IF WObj.robhold OR (NOT WObj.ufprog) OR WObj.ufmec <> "" RAISE ERR_SC_BADARG;
        IF Present(Soft) arg.mode := MODE_SOFT;
        IF Present(Contact) arg.mode := MODE_CONTACT;
        IF Present(VerifyAt) arg.verifyAt := VerifyAt;
        IF Present(VerifyAt) arg.verifyOf := 0;
        IF Present(Points) arg.points := Points;
        IF Present(ContactRadius) arg.rc := ContactRadius;
        IF Present(MaxVerify) arg.maxVerify := MaxVerify;
        IF arg.points <> Trunc(arg.points) OR arg.points < 4 OR arg.points > SC_PRB_MAXPTS
            RAISE ERR_SC_BADARG;
        IF (NOT arg.rc > 0) OR (NOT arg.maxVerify > 0) RAISE ERR_SC_BADARG;
        IF Count <> Trunc(Count) OR Count < 1 OR Count > Dim(Nominal, 1) RAISE ERR_SC_BADARG;
        FOR i FROM 1 TO Count DO
            IF Distance(arg.verifyAt, Nominal{i}) < SC_WOBJ_MATCHTOL arg.verifyOf := i;
        ENDFOR
        axis := ToolZ(Teach.rot);
        IF NOT axis.z < -DOWN_COS RAISE ERR_SC_BADARG;
        pRef := SphereRef(wobj0, PoseVect(ObjFrame(WObj), arg.verifyAt), Teach, arg.rc);
        arg.zTravel := pRef.trans.z;
        FOR i FROM 1 TO Count DO
            pRef := SphereRef(wobj0, PoseVect(ObjFrame(WObj), Nominal{i}), Teach, arg.rc);
            IF pRef.trans.z > arg.zTravel arg.zTravel := pRef.trans.z;
        ENDFOR
        IF Present(TcpStart) THEN
            IF TcpStart.trans.z > arg.zTravel arg.zTravel := TcpStart.trans.z;
        ENDIF
        arg.zTravel := arg.zTravel + SC_FLOW_LIFT;
    ENDPROC

    ! The TCP calibration at TcpStart (cup or sphere), shown to the operator (scTcpApply:
    ! accepted into flowTool, the scratch tool; rejected: ERR_SC_REJECTED). The clock stops
    ! while the operator answers. SigmaTcp: the TCP's 1-sigma in world axes for the tool held
    ! in Teach's orientation, in which every sphere is probed.
    LOCAL PROC CalibrateTcp(robtarget TcpStart, robtarget Teach, scflowargs arg, VAR iodev Log,
        VAR clock Clk, INOUT scflowres Res, INOUT pos SigmaTcp \switch TcpCup \num Settle)
        VAR sctcpres tcpRes;

        TPWrite "TCP calibration";
        Transfer TcpStart, arg.zTravel;
        IF Present(TcpCup) THEN
            ! Start lies in free air above the seat; the sphere method starts above Reference
            MoveL TcpStart, TRAVEL, fine, flowTool \WObj:=wobj0;
            scTcpCalibCup flowTool, TcpStart, SC_FLOW_TCPPOSES, tcpRes \Settle?Settle;
        ELSE
            scTcpCalibSphere flowTool, TcpStart, SC_FLOW_TCPPOSES, tcpRes
                \ContactRadius:=arg.rc \Settle?Settle;
        ENDIF
        LogPos Log, "tcp,result", tcpRes.tcp;
        Write Log, "tcp,resid," + NumToStr(tcpRes.maxErr, 4) + "," + NumToStr(tcpRes.meanErr, 4)
            + "," + NumToStr(tcpRes.poses, 0);
        Write Log, "tcp,sigma," + Triple(tcpRes.sigma, 4) + "," + NumToStr(tcpRes.k2, 4);
        ClkStop Clk;
        scTcpApply tcpRes, flowTool, flowToolOld, SC_FLOW_TCPMAXERR;
        ClkStart Clk;
        TPWrite "TCP kept until the work object is OK";
        Write Log, "answer,tcp,OK";
        Res.tcpDone := TRUE;
        Res.tcp := tcpRes.tcp;
        Res.tcpMaxErr := tcpRes.maxErr;
        ! the TCP error moves every measured centre alike (the orientation is Teach's)
        SigmaTcp := WorldSigma(tcpRes.sigma, Teach);
    ENDPROC

    ! Every reference sphere located, probed and fitted in world (wobj0), then the work
    ! object corrected into Res.wobj (scWobjCorrect with the fits' sigmas and, after a TCP
    ! calibration, its sigma as the common error).
    LOCAL PROC MeasureAll(PERS wobjdata WObj, pos Nominal{*}, num Count, robtarget Teach,
        scflowargs arg, VAR iodev Log, pos SigmaTcp, INOUT string Phase, INOUT scflowres Res
        \VAR signaldi Contact \num Settle \num MaxErr \num MeanErr \switch OFrame
        \INOUT scsphfit Fits{*} \num LocSoftness)
        VAR pos measured{SC_WOBJ_MAXPTS};
        VAR pos sigma{SC_WOBJ_MAXPTS};
        VAR scsphfit fit;
        VAR robtarget pRef;
        VAR string label;

        FOR i FROM 1 TO Count DO
            Phase := "sphere " + NumToStr(i, 0);
            label := "Sphere " + NumToStr(i, 0) + " of " + NumToStr(Count, 0);
            pRef := SphereRef(wobj0, PoseVect(ObjFrame(WObj), Nominal{i}), Teach, arg.rc);
            MeasureSphere "S" + NumToStr(i, 0), label, wobj0, pRef, arg, Log, fit
                \Contact?Contact \Settle?Settle \LocSoftness?LocSoftness;
            measured{i} := fit.centre;
            sigma{i} := fit.sigma;
            IF Present(Fits) Fits{i} := fit;
        ENDFOR
        Res.spheres := Count;
        Phase := "correction";
        Correct WObj, Nominal, measured, sigma, Count, Log, SigmaTcp, Res \MaxErr?MaxErr
            \MeanErr?MeanErr \OFrame?OFrame;
    ENDPROC

    ! The work object corrected into Res.wobj (scWobjCorrect with the fits' sigmas and the
    ! TCP's as the common error, zero without a TCP calibration), logged. A failed correction
    ! says first which sphere to check: in the log (corr,fail or corr,pair) and on the pendant.
    LOCAL PROC Correct(PERS wobjdata WObj, pos Nominal{*}, pos Measured{*}, pos Sigma{*},
        num Count, VAR iodev Log, pos SigmaTcp, INOUT scflowres Res \num MaxErr
        \num MeanErr \switch OFrame)
        VAR scwobjres diag;
        VAR num first;
        VAR num second;
        VAR num diff;

        LogPos Log, "corr,common", SigmaTcp;
        diag.maxIndex := 0;
        scWobjCorrect WObj, Nominal, Measured, Count, Res.wobj \Sigma:=Sigma
            \CommonSigma:=SigmaTcp \OFrame?OFrame \MaxErr?MaxErr \MeanErr?MeanErr
            \Diagnosis:=diag;
        LogCorrection Log, Res.wobj;
    ERROR
        ! the integrator's clue before the error goes on to scCalibrate's end line
        IF ERRNO = ERR_SC_MISMATCH THEN
            scWobjWorstPair Nominal, Measured, Count, first, second, diff;
            Write Log, "corr,pair," + NumToStr(first, 0) + "," + NumToStr(second, 0) + ","
                + NumToStr(diff, 4);
            TPWrite "Check sphere " + NumToStr(first, 0) + " or " + NumToStr(second, 0);
        ELSEIF diag.maxIndex > 0 THEN
            Write Log, "corr,fail," + NumToStr(diag.maxErr, 4) + "," + NumToStr(diag.meanErr, 4)
                + "," + NumToStr(diag.maxIndex, 0) + "," + Flag(diag.inverted);
            TPWrite "Check sphere " + NumToStr(diag.maxIndex, 0) + " (resid "
                + NumToStr(diag.maxErr, 2) + " mm)";
        ENDIF
        RAISE;
    ENDPROC

    ! One sphere (Tag in the log, Label on the pendant): the travel to above pRef (its
    ! Reference in WObj at the expected centre), the coarse location (scLocateSphere), the
    ! fine probing at the located centre (ProbeSphere in the mode), the fit (in WObj).
    LOCAL PROC MeasureSphere(string Tag, string Label, PERS wobjdata WObj, robtarget pRef,
        scflowargs arg, VAR iodev Log, INOUT scsphfit Fit \VAR signaldi Contact \num Settle
        \num LocSoftness)
        VAR pos points{SC_PRB_MAXPTS};
        VAR pos posCentre;
        VAR num radius;
        VAR robtarget pFine;

        LogPos Log, "sphere," + Tag + ",expected", pRef.trans + arg.rc * ToolZ(pRef.rot);
        Transfer InWorld(WObj, pRef), arg.zTravel;
        TPWrite Label + ": locating";
        scLocateSphere flowTool, WObj, pRef, posCentre \ContactRadius:=arg.rc \Settle?Settle
            \Softness?LocSoftness \Located:=pFine;
        LogPos Log, "sphere," + Tag + ",located", posCentre;
        TPWrite Label + ": probing";
        Probe WObj, pFine, arg, points \Contact?Contact \Settle?Settle;
        FOR j FROM 1 TO arg.points DO
            LogPos Log, "point," + Tag + "," + NumToStr(j, 0), points{j};
        ENDFOR
        scFitSphere points, posCentre, radius \Count:=arg.points \Result:=Fit;
        LogFit Log, Tag, Fit, points;
    ENDPROC

    ! ProbeSphere with the scratch tool in the mode: \ZeroForce, \Contact, or soft.
    LOCAL PROC Probe(PERS wobjdata WObj, robtarget pRef, scflowargs arg, INOUT pos Points{*}
        \VAR signaldi Contact \num Settle)
        IF arg.mode = MODE_ZEROFORCE THEN
            ProbeSphere flowTool, WObj, pRef, arg.points, Points \ContactRadius:=arg.rc
                \Settle?Settle \ZeroForce;
        ELSE
            ProbeSphere flowTool, WObj, pRef, arg.points, Points \ContactRadius:=arg.rc
                \Settle?Settle \Contact?Contact;
        ENDIF
    ENDPROC

    ! The verification before anything is written: the sphere at VerifyAt located, probed
    ! and fitted in flowWobj, a copy of WObj holding the corrected frame; its distance from
    ! VerifyAt into Res.verifyErr; above MaxVerify: ERR_SC_VERIFY.
    LOCAL PROC Verify(PERS wobjdata WObj, robtarget Teach, scflowargs arg, VAR iodev Log,
        INOUT scflowres Res \VAR signaldi Contact \num Settle \num LocSoftness)
        VAR scsphfit fit;

        flowWobj := WObj;
        IF Res.wobj.oframe THEN
            flowWobj.oframe := Res.wobj.frame;
        ELSE
            flowWobj.uframe := Res.wobj.frame;
        ENDIF
        IF arg.verifyOf > 0 TPWrite "Verify (sphere " + NumToStr(arg.verifyOf, 0) + " again)";
        MeasureSphere "V", "Verify", flowWobj, SphereRef(flowWobj, arg.verifyAt, Teach, arg.rc),
            arg, Log, fit \Contact?Contact \Settle?Settle \LocSoftness?LocSoftness;
        Res.verifyCentre := fit.centre;
        Res.verifyErr := Distance(fit.centre, arg.verifyAt);
        Write Log, "verify,error," + NumToStr(Res.verifyErr, 4) + ","
            + NumToStr(arg.maxVerify, 4);
        TPWrite "Verify " + NumToStr(Res.verifyErr, 3) + " mm (max "
            + NumToStr(arg.maxVerify, 3) + ")";
        IF Res.verifyErr > arg.maxVerify RAISE ERR_SC_VERIFY;
    ENDPROC

    ! Stiff, with flowTool in wobj0: straight up or down to the travel plane zTravel (Lift),
    ! along it to above pTo (turning into its orientation), where the next step goes down.
    LOCAL PROC Transfer(robtarget pTo, num zTravel)
        VAR robtarget pVia;

        Lift zTravel;
        pVia := pTo;
        pVia.trans.z := zTravel;
        MoveL pVia, TRAVEL, fine, flowTool \WObj:=wobj0;
    ENDPROC

    ! Stiff, straight up or down from where the robot stands to the travel plane zTravel.
    LOCAL PROC Lift(num zTravel)
        VAR robtarget pUp;

        pUp := CRobT(\Tool:=flowTool \WObj:=wobj0);
        pUp.trans.z := zTravel;
        MoveL pUp, TRAVEL, fine, flowTool \WObj:=wobj0;
    ENDPROC

    ! ProbeSphere's Reference in WObj for a sphere centred at posCentre (WObj): the probe
    ! rc above it against the tool z, in Teach's world orientation and configuration.
    LOCAL FUNC robtarget SphereRef(PERS wobjdata WObj, pos posCentre, robtarget Teach,
        num rc)
        VAR robtarget pRef;
        VAR pose pObj;

        pRef := Teach;
        pObj := PoseMult(PoseInv(ObjFrame(WObj)), [[0, 0, 0], Teach.rot]);
        pRef.rot := pObj.rot;
        pRef.trans := posCentre - rc * ToolZ(pRef.rot);
        RETURN pRef;
    ENDFUNC

    ! The robtarget pTarget (in WObj) expressed in wobj0.
    LOCAL FUNC robtarget InWorld(PERS wobjdata WObj, robtarget pTarget)
        VAR robtarget pWorld;
        VAR pose pObj;

        pObj := PoseMult(ObjFrame(WObj), [pTarget.trans, pTarget.rot]);
        pWorld := pTarget;
        pWorld.trans := pObj.trans;
        pWorld.rot := pObj.rot;
        RETURN pWorld;
    ENDFUNC

    ! WObj's object frame in world: uframe * oframe (a fixed work object).
    LOCAL FUNC pose ObjFrame(PERS wobjdata WObj)
        RETURN PoseMult(WObj.uframe, WObj.oframe);
    ENDFUNC

    ! The tool z axis of the orientation q.
    LOCAL FUNC pos ToolZ(orient q)
        RETURN PoseVect([[0, 0, 0], q], [0, 0, 1]);
    ENDFUNC

    ! The 1-sigma per world axis of the TCP error Sigma (1-sigma per flange axis) for the tool
    ! held in Teach's orientation: sqrt of the diagonal of R diag(Sigma^2) R^T.
    LOCAL FUNC pos WorldSigma(pos Sigma, robtarget Teach)
        VAR pose flange;
        VAR orient rotFlange;
        VAR pos col{3};
        VAR pos var2;

        flange := PoseMult([[0, 0, 0], Teach.rot], PoseInv(flowTool.tframe));
        rotFlange := flange.rot;
        col{1} := PoseVect([[0, 0, 0], rotFlange], [Sigma.x, 0, 0]);
        col{2} := PoseVect([[0, 0, 0], rotFlange], [0, Sigma.y, 0]);
        col{3} := PoseVect([[0, 0, 0], rotFlange], [0, 0, Sigma.z]);
        var2 := [0, 0, 0];
        FOR j FROM 1 TO 3 DO
            var2.x := var2.x + col{j}.x * col{j}.x;
            var2.y := var2.y + col{j}.y * col{j}.y;
            var2.z := var2.z + col{j}.z * col{j}.z;
        ENDFOR
        RETURN [Sqrt(var2.x), Sqrt(var2.y), Sqrt(var2.z)];
    ENDFUNC

    ! The summary on the pendant (rows at most 40 characters).
    LOCAL PROC Report(scflowres Res)
        TPWrite "SphereCal " + SC_VERSION + ": work object set";
        IF Res.tcpDone THEN
            TPWrite "TCP calibrated, resid " + NumToStr(Res.tcpMaxErr, 3) + " mm";
        ELSE
            TPWrite "TCP unchanged";
        ENDIF
        TPWrite "Correction " + NumToStr(Res.wobj.transMm, 3) + " mm "
            + NumToStr(Res.wobj.rotDeg, 3) + " deg";
        TPWrite "Fit resid max " + NumToStr(Res.wobj.maxErr, 3) + " mm, "
            + NumToStr(Res.spheres, 0) + " spheres";
        TPWrite "u95 " + NumToStr(Res.wobj.u95Pos, 3) + " mm "
            + NumToStr(Res.wobj.u95Rot, 4) + " deg";
        TPWrite "Verify " + NumToStr(Res.verifyErr, 3) + " mm";
        TPWrite "Cycle " + NumToStr(Res.cycleTime, 1) + " s";
    ENDPROC

    ! Open a new log: HOME:/LogDir/SC_yyyymmdd_hhmmss.csv (a suffix _2, _3, ... when that
    ! name exists), the directory made when missing; LogDir "" puts it in HOME: itself.
    LOCAL PROC OpenLog(VAR iodev Log, INOUT bool IsOpen, INOUT string File \string LogDir)
        VAR string sDir := SC_FLOW_LOGDIR;
        VAR string base := "HOME:";
        VAR string stamp;
        VAR num k := 1;

        IF Present(LogDir) sDir := LogDir;
        IF StrLen(sDir) > MAXDIRLEN RAISE ERR_SC_BADARG;
        IF sDir <> "" THEN
            base := "HOME:/" + sDir;
            MakeLogDir base;
        ENDIF
        stamp := base + "/SC_" + StrPart(CDate(), 1, 4) + StrPart(CDate(), 6, 2)
            + StrPart(CDate(), 9, 2) + "_" + StrPart(CTime(), 1, 2) + StrPart(CTime(), 4, 2)
            + StrPart(CTime(), 7, 2);
        File := stamp + ".csv";
        WHILE IsFile(File) DO
            k := k + 1;
            File := stamp + "_" + NumToStr(k, 0) + ".csv";
        ENDWHILE
        Open File, Log \Write;
        IsOpen := TRUE;
        TPWrite "Log " + StrPart(File, StrLen(base) + 2, StrLen(File) - StrLen(base) - 1);
    ENDPROC

    ! The directory Path made, or kept when it is there: MakeDir raises ERR_FILEEXIST then. So
    ! no IsFile reading of a missing directory is relied on (docs/rapid-assumptions.md, l).
    LOCAL PROC MakeLogDir(string Path)
        MakeDir Path;
    ERROR
        ! already there: fine, the log goes into it; anything else goes on (no log, no motion)
        IF ERRNO = ERR_FILEEXIST RETURN;
        RAISE;
    ENDPROC

    ! The log's first lines: format, version, date and time, the tool and work object given,
    ! Teach's orientation and configuration.
    LOCAL PROC LogHeader(VAR iodev Log, PERS tooldata Tool, PERS wobjdata WObj,
        robtarget Teach)
        Write Log, "log,SphereCal," + SC_VERSION + "," + NumToStr(LOG_FORMAT, 0);
        Write Log, "date," + CDate() + "," + CTime();
        LogPose Log, "tool,tframe", Tool.tframe;
        LogPose Log, "wobj,uframe", WObj.uframe;
        LogPose Log, "wobj,oframe", WObj.oframe;
        LogPose Log, "teach", [Teach.trans, Teach.rot];
        Write Log, "teach,conf," + NumToStr(Teach.robconf.cf1, 0) + ","
            + NumToStr(Teach.robconf.cf4, 0) + "," + NumToStr(Teach.robconf.cf6, 0) + ","
            + NumToStr(Teach.robconf.cfx, 0);
    ENDPROC

    ! The resolved arguments and the nominal centres (object frame).
    LOCAL PROC LogArgs(VAR iodev Log, scflowargs arg, pos Nominal{*}, num Count
        \robtarget TcpStart \switch TcpCup \num MaxErr \num MeanErr \switch OFrame)
        VAR string text;

        Write Log, "args,count," + NumToStr(Count, 0) + ",points," + NumToStr(arg.points, 0)
            + ",rc," + NumToStr(arg.rc, 3);
        text := "zeroforce";
        IF arg.mode = MODE_SOFT text := "soft";
        IF arg.mode = MODE_CONTACT text := "contact";
        Write Log, "args,mode," + text;
        text := "none";
        IF Present(TcpStart) text := "sphere";
        IF Present(TcpCup) AND Present(TcpStart) text := "cup";
        Write Log, "args,tcp," + text;
        Write Log, "args,limits," + Limit(SC_WOBJ_MAXERR \Value?MaxErr) + ","
            + Limit(SC_WOBJ_MEANERR \Value?MeanErr) + "," + NumToStr(arg.maxVerify, 4);
        text := "uframe";
        IF Present(OFrame) text := "oframe";
        Write Log, "args,frame," + text;
        FOR i FROM 1 TO Count DO
            LogPos Log, "nominal,S" + NumToStr(i, 0), Nominal{i};
        ENDFOR
        LogPos Log, "nominal,V", arg.verifyAt;
        text := "independent";
        IF arg.verifyOf > 0 text := "refit," + NumToStr(arg.verifyOf, 0);
        Write Log, "args,verify," + text;
    ENDPROC

    ! The limit used: Value if given, else Fallback (WobjCalib's own), 4 decimals.
    LOCAL FUNC string Limit(num Fallback \num Value)
        IF Present(Value) RETURN NumToStr(Value, 4);
        RETURN NumToStr(Fallback, 4);
    ENDFUNC

    ! One fit: centre, radius and residuals, sigma, and each point's distance from the sphere.
    LOCAL PROC LogFit(VAR iodev Log, string Tag, scsphfit Fit, pos Points{*})
        LogPos Log, "fit," + Tag + ",centre", Fit.centre;
        Write Log, "fit," + Tag + ",radius," + NumToStr(Fit.radius, 4) + ","
            + NumToStr(Fit.rms, 4) + "," + NumToStr(Fit.maxErr, 4) + ","
            + NumToStr(Fit.maxIndex, 0);
        Write Log, "fit," + Tag + ",sigma," + Triple(Fit.sigma, 4) + "," + NumToStr(Fit.k2, 4);
        FOR j FROM 1 TO Fit.count DO
            Write Log, "resid," + Tag + "," + NumToStr(j, 0) + ","
                + NumToStr(Distance(Points{j}, Fit.centre) - Fit.radius, 4);
        ENDFOR
    ENDPROC

    ! The correction: the new frame and the one it replaces, sizes, residuals, uncertainty.
    LOCAL PROC LogCorrection(VAR iodev Log, scwobjres Wobj)
        LogPose Log, "corr,frame", Wobj.frame;
        LogPose Log, "corr,old", Wobj.old;
        Write Log, "corr,size," + NumToStr(Wobj.transMm, 4) + "," + NumToStr(Wobj.rotDeg, 5);
        Write Log, "corr,resid," + NumToStr(Wobj.maxErr, 4) + "," + NumToStr(Wobj.meanErr, 4)
            + "," + NumToStr(Wobj.maxIndex, 0);
        Write Log, "corr,u95," + NumToStr(Wobj.u95Pos, 4) + "," + NumToStr(Wobj.u95Rot, 5);
        Write Log, "corr,flags," + NumToStr(Wobj.count, 0) + "," + Flag(Wobj.oframe) + ","
            + Flag(Wobj.inverted);
    ENDPROC

    LOCAL FUNC string Flag(bool b)
        IF b RETURN "1";
        RETURN "0";
    ENDFUNC

    ! Tag,x,y,z in mm with 3 decimals.
    LOCAL PROC LogPos(VAR iodev Log, string Tag, pos p)
        Write Log, Tag + "," + Triple(p, 3);
    ENDPROC

    ! Tag,pos,x,y,z and Tag,rot,q1,q2,q3,q4.
    LOCAL PROC LogPose(VAR iodev Log, string Tag, pose p)
        LogPos Log, Tag + ",pos", p.trans;
        Write Log, Tag + ",rot," + NumToStr(p.rot.q1, 6) + "," + NumToStr(p.rot.q2, 6) + ","
            + NumToStr(p.rot.q3, 6) + "," + NumToStr(p.rot.q4, 6);
    ENDPROC

    ! "x,y,z" with the given decimals.
    LOCAL FUNC string Triple(pos p, num decimals)
        RETURN NumToStr(p.x, decimals) + "," + NumToStr(p.y, decimals) + ","
            + NumToStr(p.z, decimals);
    ENDFUNC

    ! The error path: the log's last line (the error's name and the step), closed.
    LOCAL PROC CloseOnError(VAR iodev Log, INOUT bool IsOpen, string Phase, errnum Err)
        IF NOT IsOpen RETURN;
        Write Log, "end,ERROR," + ErrName(Err) + "," + Phase;
        Close Log;
        IsOpen := FALSE;
    ENDPROC

    ! The name of an error the flow may meet (the library's, then the likeliest system ones).
    LOCAL FUNC string ErrName(errnum Err)
        IF Err = ERR_SC_VERIFY RETURN "ERR_SC_VERIFY";
        IF Err = ERR_SC_BADARG RETURN "ERR_SC_BADARG";
        IF Err = ERR_SC_REJECTED RETURN "ERR_SC_REJECTED";
        IF Err = ERR_SC_RANKDEF RETURN "ERR_SC_RANKDEF";
        IF Err = ERR_SC_NOCONTACT RETURN "ERR_SC_NOCONTACT";
        IF Err = ERR_SC_EARLYCONTACT RETURN "ERR_SC_EARLYCONTACT";
        IF Err = ERR_SC_ZFEXTRAP RETURN "ERR_SC_ZFEXTRAP";
        IF Err = ERR_SC_CONTACTHIGH RETURN "ERR_SC_CONTACTHIGH";
        IF Err = ERR_SC_NOSIGNAL RETURN "ERR_SC_NOSIGNAL";
        IF Err = ERR_SC_FEWPTS RETURN "ERR_SC_FEWPTS";
        IF Err = ERR_SC_MANYPTS RETURN "ERR_SC_MANYPTS";
        IF Err = ERR_SC_DEGENERATE RETURN "ERR_SC_DEGENERATE";
        IF Err = ERR_SC_NOCONV RETURN "ERR_SC_NOCONV";
        IF Err = ERR_SC_FEWPOSES RETURN "ERR_SC_FEWPOSES";
        IF Err = ERR_SC_NOSEAT RETURN "ERR_SC_NOSEAT";
        IF Err = ERR_SC_TCPRESID RETURN "ERR_SC_TCPRESID";
        RETURN WobjErrName(Err);
    ENDFUNC

    ! ErrName continued: WobjCalib's errors and the system errors of motion and pendant.
    LOCAL FUNC string WobjErrName(errnum Err)
        IF Err = ERR_SC_LOCFIT RETURN "ERR_SC_LOCFIT";
        IF Err = ERR_SC_FEWSPHERES RETURN "ERR_SC_FEWSPHERES";
        IF Err = ERR_SC_COLLINEAR RETURN "ERR_SC_COLLINEAR";
        IF Err = ERR_SC_MISMATCH RETURN "ERR_SC_MISMATCH";
        IF Err = ERR_SC_FRAMECHECK RETURN "ERR_SC_FRAMECHECK";
        IF Err = ERR_SC_WOBJRESID RETURN "ERR_SC_WOBJRESID";
        IF Err = ERR_FRAME RETURN "ERR_FRAME";
        IF Err = ERR_COLL_STOP RETURN "ERR_COLL_STOP";
        IF Err = ERR_ROBLIMIT RETURN "ERR_ROBLIMIT";
        IF Err = ERR_OUTSIDE_REACH RETURN "ERR_OUTSIDE_REACH";
        IF Err = ERR_TP_NO_CLIENT RETURN "ERR_TP_NO_CLIENT";
        IF Err = ERR_TP_MAXTIME RETURN "ERR_TP_MAXTIME";
        IF Err = ERR_FILEACC RETURN "ERR_FILEACC";
        RETURN "ERRNO " + NumToStr(Err, 0);
    ENDFUNC
ENDMODULE
