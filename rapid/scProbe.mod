MODULE scProbe(SYSMODULE, NOSTEPIN)
    ! Copyright (c) 2026 the SphereCal contributors; MIT licence (LICENSE in the repository).
    !
    ! SphereCal scProbe: touch a fixed sphere with a spherical probe at Count points of the
    ! thesis's spiral and return the contact points, ready for scFitSphere: under soft servo
    ! (default), with two pushes per touch extrapolated to zero force (\ZeroForce), or with a
    ! stiff SearchL on an electric contact signal after a soft approach (\Contact). Needs
    ! LinAlgQR (ERR_SC_BADARG).
    !
    ! Public:
    !   ProbeSphere Tool, WObj, Reference, Count, Points [\ContactRadius] [\Cap]
    !       [\StartAngle] [\OuterRadius] [\InnerRadius] [\Standoff] [\Travel] [\Search]
    !       [\Approach] [\Settle] [\Softness] [\FreeTol] [\CycleTime]
    !       [\ZeroForce] | [\Contact] [\Touches]
    !   scZeroForce(ReadA, ReadB, InnerA, InnerB, Approach): the zero-force extrapolation
    !   RECORD scprbtouch: one touch's readings, lags and contact point (\Touches)
    !   scProbeBookErrors   books ERR_SC_NOCONTACT, ERR_SC_EARLYCONTACT, ERR_SC_ZFEXTRAP,
    !                       ERR_SC_CONTACTHIGH and ERR_SC_NOSIGNAL in advance, and LinAlgQR's
    !                       ERR_SC_BADARG, ERR_SC_RANKDEF and ERR_SC_REJECTED (scLsqBookErrors)
    !   scSoftOn, scSoftStop, scSoftBackOut, scSoftRetreat, scSoftStiffen: the soft-servo
    !       steps below, shared with TcpCalib (docs/api.md, "Soft-servo helpers")
    !   scPrbTravel Centre, DirNow, ToDir, ContactRadius, OuterRadius, Speed, Tool, WObj:
    !       the great-circle travel between outer points, shared with TcpCalib
    !   CONST SC_PRB_MAXPTS, SC_PRB_MAXPUSH, SC_PRB_PHISTEP, SC_PRB_MAXCAP,
    !       SC_PRB_OUTERGAP, SC_PRB_SEARCHSTEP, SC_PRB_FREETOL, SC_PRB_ZFSTEP, SC_PRB_ZFGAIN,
    !       SC_PRB_CONTACTVMAX
    !   Reference: the probe centre (Tool) right above the nominal sphere centre,
    !   ContactRadius away along the tool's -z axis (tool z points at the sphere), as the
    !   thesis teaches it. Points{1..Count} get the contact points in WObj. Writes
    !   "Point i of N" on the pendant. No module data carries state between calls.
    !   RECORD scprbargs is internal (ProbeSphere's resolved arguments), not part of the API.
    !
    ! Safety: every move outside OuterRadius is stiff, in free air, and keeps at least half of
    ! the air gap (OuterRadius - ContactRadius) around the contact sphere; soft servo is on only
    ! from OuterRadius inwards: a soft search checked every SC_PRB_SEARCHSTEP mm, then the push,
    ! which ends at InnerRadius (at most SC_PRB_MAXPUSH inside the nominal contact); every move
    ! under soft servo ends at a stop point that waits a bounded time for its in-position
    ! criteria (a held probe may never meet them: PUSH_MAXTIME for the push, FREE_MAXTIME for
    ! search steps and back-outs); soft servo is switched off (soft and \ZeroForce) only after
    ! the back-out to the outer point has been checked to arrive there (reference and arm
    ! together in free air); every exit path (normal, ERROR, UNDO) switches soft servo off; after
    ! a collision stop the handler commands no motion and, like UNDO and a held back-out,
    ! stiffens with the slow ramp STIFF_RAMP. \Contact approaches as the soft mode does, to
    ! rc + Standoff, and on every touch pushes softly to InnerRadius and requires the signal high
    ! there, then backs out, checked; soft servo goes off there, in free air; the one stiff move
    ! inside that radius is a SearchL \Stop on the signal (checked low first) at the Approach
    ! speed, at most SC_PRB_CONTACTVMAX: it never runs on a signal not seen high within the same
    ! touch.
    !
    ! Errors RAISEd to the caller (see docs/api.md):
    !   ERR_SC_NOCONTACT     a soft push reached InnerRadius without contact: sphere missing
    !                        or misplaced (every mode); \Contact: or the measuring search
    !                        reached InnerRadius without an edge although the same touch's
    !                        push saw the signal high: the sphere moved away or an
    !                        intermittent signal (the robot has backed out to the outer
    !                        point, stiff)
    !   ERR_SC_EARLYCONTACT  contact on the soft search before the expected surface (every
    !                        mode): an obstacle, conductive or not, or a displaced sphere
    !                        (backed out to the outer point, stiff); or held on the way out:
    !                        a back-out ended more than FreeTol from its target (stiffened
    !                        slowly where it stands)
    !   ERR_SC_ZFEXTRAP      \ZeroForce: the deeper push did not raise the servo lag by
    !                        SC_PRB_ZFGAIN of its extra depth, or the extrapolation moves the
    !                        reading inward or more than SC_PRB_MAXPUSH (backed out, stiff)
    !   ERR_SC_CONTACTHIGH   \Contact: the signal is high at the outer point or before the
    !                        measuring search (stuck signal, the I/O unit down, the probe
    !                        resting on something); that search has not moved (backed out,
    !                        stiff)
    !   ERR_SC_NOSIGNAL      \Contact, any touch: the soft push rests the probe on the sphere
    !                        but the signal stays low: check the probe circuit (backed out
    !                        softly, stiff at the outer point)
    !   ERR_SC_BADARG        Count not an integer, outside 4..SC_PRB_MAXPTS or larger than
    !                        Points or Touches, InnerRadius not inside ContactRadius or deeper
    !                        than SC_PRB_MAXPUSH (with \ZeroForce: InnerRadius - SC_PRB_ZFSTEP),
    !                        Standoff <= 0, OuterRadius <= ContactRadius + Standoff, Settle < 0,
    !                        a speed, radius, cap, softness or FreeTol out of range, with
    !                        \Contact an Approach speed above SC_PRB_CONTACTVMAX (before any
    !                        motion); scZeroForce: InnerB not deeper than InnerA, or a zero
    !                        Approach
    !   Errors of the motion instructions (ERR_OUTSIDE_REACH, ERR_COLL_STOP, ...) are passed
    !   on unchanged, with soft servo off.

    ! Most points one call probes (scFitSphere's capacity).
    CONST num SC_PRB_MAXPTS := 100;
    ! Deepest push below the nominal contact surface, mm.
    CONST num SC_PRB_MAXPUSH := 5;
    ! Angle between consecutive spiral points, degrees (the thesis's pattern).
    CONST num SC_PRB_PHISTEP := 80;
    ! Widest cap, degrees: beyond it the approach comes from below, where the post stands.
    CONST num SC_PRB_MAXCAP := 150;
    ! Default OuterRadius - ContactRadius: the air gap of every stiff move, mm.
    CONST num SC_PRB_OUTERGAP := 25;
    ! Longest soft search segment between two position checks, mm.
    CONST num SC_PRB_SEARCHSTEP := 5;
    ! Default of \FreeTol, mm: a reported position this close to the commanded end point
    ! means the move was not stopped by a contact (docs/api.md says why 0.3 mm is safe).
    CONST num SC_PRB_FREETOL := 0.3;
    ! \ZeroForce: the second push of a touch goes this much deeper than InnerRadius, mm.
    CONST num SC_PRB_ZFSTEP := 2;
    ! \ZeroForce: the servo lag must grow by at least this fraction of the extra depth of the
    ! second push, else the extrapolation is refused (ERR_SC_ZFEXTRAP).
    CONST num SC_PRB_ZFGAIN := 0.1;
    ! \Contact: the fastest measuring search, mm/s. A SearchL \Stop rests about
    ! (0.063 s stop time + the latch latency, estimated 0.005 s + 3 x 0.002 s jitter) x v
    ! = 0.074 s x v past the contact: 0.37 mm at 5 mm/s, which the probe's give must exceed
    ! (0.5 mm in the presets; docs/rapid-assumptions.md, z8).
    CONST num SC_PRB_CONTACTVMAX := 5;
    ! Longest waits of the stop points under soft servo for their in-position criteria, s
    ! (scSoftStop): a probe held by the sphere or an obstacle may never meet them; then the
    ! robot goes on. Both values are estimates (docs/rapid-assumptions.md, v).
    ! The push is always held by the sphere: short (cycle time), the held probe rests where
    ! it was stopped and WaitTime Settle follows.
    LOCAL CONST num PUSH_MAXTIME := 0.1;
    ! scZeroForce: an inward shift of the point up to this is rounding, mm (num of robot-scale
    ! coordinates, about 6E-5 mm, amplified by eA / gain, at most about 20).
    LOCAL CONST num ZF_ROUNDING := 0.002;
    ! Search steps and back-outs are held only in error cases: long enough for a soft arm's
    ! lag to settle, so that CPos does not read lag as contact. Free moves meet the criteria
    ! earlier (0.1 s is the simulated cell's settle_fine), so they cost no more.
    LOCAL CONST num FREE_MAXTIME := 1;
    ! SoftDeact ramp (percent of the default ramp time, >= 100) where the probe may rest on
    ! the sphere with its reference inside it (collision stop, UNDO, a failed or held
    ! back-out): stiffening towards that reference builds the force up slowly (docs/api.md,
    ! "After an error"); it commands no motion.
    LOCAL CONST num STIFF_RAMP := 500;
    ! ProbeSphere's modes (scprbargs.mode)
    LOCAL CONST num MODE_SOFT := 0;
    LOCAL CONST num MODE_ZEROFORCE := 1;
    LOCAL CONST num MODE_CONTACT := 2;
    ! The outcomes of one SearchL (SearchOnce)
    LOCAL CONST num SEARCH_HIT := 0;
    LOCAL CONST num SEARCH_NONE := 1;
    LOCAL CONST num SEARCH_HIGH := 2;

    VAR errnum ERR_SC_NOCONTACT := -1;
    VAR errnum ERR_SC_EARLYCONTACT := -1;
    VAR errnum ERR_SC_ZFEXTRAP := -1;
    VAR errnum ERR_SC_CONTACTHIGH := -1;
    VAR errnum ERR_SC_NOSIGNAL := -1;

    ! One touch (ProbeSphere \Touches): the two readings, their distances from their commanded
    ! end points along the outward approach line (under soft servo: the servo lags; \Contact's
    ! SearchPoint: its distance outside InnerRadius) and the contact point returned in Points
    ! (docs/api.md, "The Touches record").
    RECORD scprbtouch
        pos first;
        pos second;
        pos contact;
        num lagFirst;
        num lagSecond;
    ENDRECORD

    ! The arguments of one ProbeSphere call after their defaults (docs/api.md, ProbeSphere).
    RECORD scprbargs
        num rc;
        num cap;
        num phi0;
        num ro;
        num ri;
        num standoff;
        speeddata vTravel;
        speeddata vSearch;
        speeddata vApproach;
        num settle;
        num softness;
        num tolFree;
        num mode;
        num riDeep;
    ENDRECORD

    ! Book the errors of scProbe and LinAlgQR when still -1 (docs/rapid-assumptions.md, u).
    PROC scProbeBookErrors()
        IF ERR_SC_NOCONTACT = -1 BookErrNo ERR_SC_NOCONTACT;
        IF ERR_SC_EARLYCONTACT = -1 BookErrNo ERR_SC_EARLYCONTACT;
        IF ERR_SC_ZFEXTRAP = -1 BookErrNo ERR_SC_ZFEXTRAP;
        IF ERR_SC_CONTACTHIGH = -1 BookErrNo ERR_SC_CONTACTHIGH;
        IF ERR_SC_NOSIGNAL = -1 BookErrNo ERR_SC_NOSIGNAL;
        scLsqBookErrors;
    ENDPROC

    PROC ProbeSphere(PERS tooldata Tool, PERS wobjdata WObj, robtarget Reference,
        num Count, INOUT pos Points{*} \num ContactRadius \num Cap \num StartAngle
        \num OuterRadius \num InnerRadius \num Standoff \speeddata Travel
        \speeddata Search \speeddata Approach \num Settle \num Softness \num FreeTol
        \INOUT num CycleTime \switch ZeroForce | VAR signaldi Contact
        \INOUT scprbtouch Touches{*})
        VAR scprbargs arg;
        VAR scprbtouch touch;
        VAR num mode := MODE_SOFT;
        VAR clock clkCycle;
        VAR robtarget pCentre;
        VAR robtarget pOuter;
        VAR pos dirNow := [0, 0, -1];
        ! TRUE while the probe is inside the outer point on the approach line (soft servo may
        ! be on): the error path then backs out to pOuter first
        VAR bool bInside := FALSE;

        scProbeBookErrors;
        IF Present(ZeroForce) mode := MODE_ZEROFORCE;
        IF Present(Contact) mode := MODE_CONTACT;
        ResolveArgs Count, Dim(Points, 1), mode, arg \ContactRadius?ContactRadius \Cap?Cap
            \StartAngle?StartAngle \OuterRadius?OuterRadius \InnerRadius?InnerRadius
            \Standoff?Standoff \Travel?Travel \Search?Search \Approach?Approach
            \Settle?Settle \Softness?Softness \FreeTol?FreeTol;
        IF Present(Touches) THEN
            IF Count > Dim(Touches, 1) RAISE ERR_SC_BADARG;
        ENDIF
        ClkReset clkCycle;
        ClkStart clkCycle;
        ! stiff from the start, whatever the caller left active
        SoftDeact;
        pCentre := RelTool(Reference, 0, 0, arg.rc);
        pOuter := At(pCentre, arg.ro, dirNow);
        ! straight out along the approach axis: Reference lies at the contact surface
        MoveL pOuter, arg.vTravel, fine, Tool \WObj:=WObj;
        FOR i FROM 1 TO Count DO
            ProbePoint i, Count, pCentre, arg, dirNow, pOuter, bInside, Tool, WObj, touch
                \Contact?Contact;
            Points{i} := touch.contact;
            IF Present(Touches) Touches{i} := touch;
        ENDFOR
        scPrbTravel pCentre, dirNow, [0, 0, -1], arg.rc, arg.ro, arg.vTravel, Tool, WObj;
        ClkStop clkCycle;
        IF Present(CycleTime) CycleTime := ClkRead(clkCycle);
    ERROR
        ! after a collision stop no motion is commanded: stiffen slowly and pass the error on
        IF ERRNO = ERR_COLL_STOP THEN
            scSoftStiffen;
            RAISE;
        ENDIF
        scSoftRetreat pOuter, bInside, arg.vTravel, arg.tolFree, Tool, WObj;
        RAISE;
    UNDO
        ! the probe may rest on the sphere: stiffen slowly (docs/api.md, ProbeSphere errors)
        scSoftStiffen;
    ENDPROC

    ! ProbeSphere's arguments with their defaults, checked (ERR_SC_BADARG) before any motion.
    ! ro and ri default relative to rc, so they are set after it.
    LOCAL PROC ResolveArgs(num count, num capacity, num mode, INOUT scprbargs arg
        \num ContactRadius \num Cap \num StartAngle \num OuterRadius \num InnerRadius
        \num Standoff \speeddata Travel \speeddata Search \speeddata Approach \num Settle
        \num Softness \num FreeTol)
        arg := [15, 110, 0, 0, 0, 2, [100, 100, 200, 15], [30, 10, 200, 15],
            [5, 10, 200, 15], 0.2, 40, SC_PRB_FREETOL, mode, 0];
        IF Present(ContactRadius) arg.rc := ContactRadius;
        IF Present(Cap) arg.cap := Cap;
        IF Present(StartAngle) arg.phi0 := StartAngle;
        arg.ro := arg.rc + SC_PRB_OUTERGAP;
        IF Present(OuterRadius) arg.ro := OuterRadius;
        arg.ri := arg.rc - 2;
        IF Present(InnerRadius) arg.ri := InnerRadius;
        arg.riDeep := arg.ri;
        IF mode = MODE_ZEROFORCE arg.riDeep := arg.ri - SC_PRB_ZFSTEP;
        IF Present(Standoff) arg.standoff := Standoff;
        IF Present(Travel) arg.vTravel := Travel;
        IF Present(Search) arg.vSearch := Search;
        IF Present(Approach) arg.vApproach := Approach;
        IF Present(Settle) arg.settle := Settle;
        IF Present(Softness) arg.softness := Softness;
        IF Present(FreeTol) arg.tolFree := FreeTol;
        CheckArgs count, capacity, arg;
        CheckSpeed arg.vTravel;
        CheckSpeed arg.vSearch;
        CheckSpeed arg.vApproach;
        IF mode = MODE_CONTACT AND arg.vApproach.v_tcp > SC_PRB_CONTACTVMAX RAISE ERR_SC_BADARG;
    ENDPROC

    ! Touch i of n: stiff travel to its outer point, the touch into Touch (TouchSoft under
    ! soft servo, or TouchContact on Contact in MODE_CONTACT, which switches soft servo on and
    ! off itself), back out to the outer point, stiffen. pOuter, bInside and dirNow are
    ! ProbeSphere's: its handler backs out to pOuter while bInside.
    LOCAL PROC ProbePoint(num i, num n, robtarget pCentre, scprbargs arg, INOUT pos dirNow,
        INOUT robtarget pOuter, INOUT bool bInside, PERS tooldata Tool, PERS wobjdata WObj,
        INOUT scprbtouch Touch \VAR signaldi Contact)
        VAR pos dirTouch;

        TPWrite "Point " + NumToStr(i, 0) + " of " + NumToStr(n, 0);
        dirTouch := Direction(arg.cap * i / n, arg.phi0 + SC_PRB_PHISTEP * (i - 1));
        scPrbTravel pCentre, dirNow, dirTouch, arg.rc, arg.ro, arg.vTravel, Tool, WObj;
        pOuter := At(pCentre, arg.ro, dirTouch);
        bInside := TRUE;
        IF arg.mode = MODE_CONTACT THEN
            TouchContact pCentre, dirTouch, arg, Contact, bInside, Tool, WObj, Touch;
        ELSE
            scSoftOn arg.softness;
            TouchSoft pCentre, dirTouch, arg, Tool, WObj, Touch;
        ENDIF
        scSoftBackOut pOuter, bInside, arg.vTravel, arg.tolFree, Tool, WObj;
        SoftDeact;
    ENDPROC

    ! Unit approach direction in the tool frame of Reference: theta from the tool's -z axis.
    LOCAL FUNC pos Direction(num theta, num phi)
        RETURN [Sin(theta) * Sin(phi), Sin(theta) * Cos(phi), (-Cos(theta))];
    ENDFUNC

    ! The target at distance r from the nominal centre pCentre along the unit direction d
    ! (tool frame of Reference), in Reference's orientation.
    LOCAL FUNC robtarget At(robtarget pCentre, num r, pos d)
        RETURN RelTool(pCentre, r * d.x, r * d.y, r * d.z);
    ENDFUNC

    ! Stiff moves in free air from the outer point in direction DirNow to the one in direction
    ! ToDir (unit vectors in the tool frame of Centre, the probe target at the nominal sphere
    ! centre): along the great circle of radius OuterRadius, in steps short enough that every
    ! straight chord keeps at least half of the air gap OuterRadius - ContactRadius; the
    ! orientation stays Centre's. DirNow becomes ToDir. Shared with TcpCalib.
    PROC scPrbTravel(robtarget Centre, INOUT pos DirNow, pos ToDir, num ContactRadius,
        num OuterRadius, speeddata Speed, PERS tooldata Tool, PERS wobjdata WObj)
        VAR num cosA;
        VAR num alpha;
        VAR num maxStep;
        VAR num steps;
        VAR num j;
        VAR num t;
        VAR pos d;

        cosA := DotProd(DirNow, ToDir);
        IF cosA > 1 cosA := 1;
        IF cosA < -1 cosA := -1;
        alpha := ACos(cosA);
        maxStep := 2 * ACos((OuterRadius + ContactRadius) / (2 * OuterRadius));
        steps := Trunc(alpha / maxStep) + 1;
        ! a WHILE loop: FOR j FROM 1 TO 0 would count down and run twice
        j := 1;
        WHILE j < steps DO
            t := j / steps;
            d := (Sin((1 - t) * alpha) * DirNow + Sin(t * alpha) * ToDir) * (1 / Sin(alpha));
            MoveL At(Centre, OuterRadius, d), Speed, fine, Tool \WObj:=WObj;
            j := j + 1;
        ENDWHILE
        MoveL At(Centre, OuterRadius, ToDir), Speed, fine, Tool \WObj:=WObj;
        DirNow := ToDir;
    ENDPROC

    ! One touch along d from its outer point (soft servo on): the soft search (SoftSearch),
    ! soft push to radius ri (must stop on the sphere), settle, read; with MODE_ZEROFORCE a
    ! second push to riDeep, settle, read, and the contact point extrapolated to zero force
    ! (scZeroForce).
    LOCAL PROC TouchSoft(robtarget pCentre, pos d, scprbargs arg, PERS tooldata Tool,
        PERS wobjdata WObj, INOUT scprbtouch Touch)
        VAR robtarget pInner;
        VAR robtarget pDeep;
        VAR pos u;

        SoftSearch pCentre, d, arg, Tool, WObj;
        pInner := At(pCentre, arg.ri, d);
        PushOn pInner, arg, Tool, WObj, Touch.first;
        Touch.second := Touch.first;
        Touch.contact := Touch.first;
        pDeep := pInner;
        u := Outward(pCentre, d, arg);
        IF arg.mode = MODE_ZEROFORCE THEN
            ! deeper without backing out: the same contact under a larger force
            pDeep := At(pCentre, arg.riDeep, d);
            Push pDeep, arg, Tool, WObj, Touch.second;
            Touch.contact := scZeroForce(Touch.first, Touch.second, pInner.trans,
                pDeep.trans, u);
        ENDIF
        Touch.lagFirst := DotProd(Touch.first - pInner.trans, u);
        Touch.lagSecond := DotProd(Touch.second - pDeep.trans, u);
    ENDPROC

    ! Under soft servo, from the outer point along d to radius rc + standoff in steps of at
    ! most SC_PRB_SEARCHSTEP, each checked to end within tolFree of its target (free air),
    ! else ERR_SC_EARLYCONTACT: any object on the way, conductive or not, holds the probe.
    LOCAL PROC SoftSearch(robtarget pCentre, pos d, scprbargs arg, PERS tooldata Tool,
        PERS wobjdata WObj)
        VAR num rNear;
        VAR num steps;
        VAR robtarget pStep;

        rNear := arg.rc + arg.standoff;
        steps := Trunc((arg.ro - rNear) / SC_PRB_SEARCHSTEP);
        IF steps * SC_PRB_SEARCHSTEP < arg.ro - rNear steps := steps + 1;
        FOR k FROM 1 TO steps DO
            pStep := At(pCentre, arg.ro - (arg.ro - rNear) * k / steps, d);
            MoveL pStep, arg.vSearch, fine \Inpos:=scSoftStop(), Tool \WObj:=WObj;
            IF Distance(CPos(\Tool:=Tool \WObj:=WObj), pStep.trans) > arg.tolFree THEN
                RAISE ERR_SC_EARLYCONTACT;
            ENDIF
        ENDFOR
    ENDPROC

    ! The soft push to Inner (Push) that must stop on the sphere: a reading within tolFree of
    ! Inner means nothing held the probe: ERR_SC_NOCONTACT.
    LOCAL PROC PushOn(robtarget Inner, scprbargs arg, PERS tooldata Tool, PERS wobjdata WObj,
        INOUT pos Reading \switch NoSettle)
        Push Inner, arg, Tool, WObj, Reading \NoSettle?NoSettle;
        IF Distance(Reading, Inner.trans) < arg.tolFree RAISE ERR_SC_NOCONTACT;
    ENDPROC

    ! Soft push to Target (a bounded stop point: the sphere holds it), settle (unless
    ! NoSettle), and the reported position into Reading.
    LOCAL PROC Push(robtarget Target, scprbargs arg, PERS tooldata Tool, PERS wobjdata WObj,
        INOUT pos Reading \switch NoSettle)
        VAR robtarget pHit;

        MoveL Target, arg.vApproach, fine \Inpos:=scSoftStop(\Push), Tool \WObj:=WObj;
        IF NOT Present(NoSettle) WaitTime arg.settle;
        pHit := CRobT(\Tool:=Tool \WObj:=WObj);
        Reading := pHit.trans;
    ENDPROC

    ! One touch along d from its outer point on the contact signal Contact: the signal must
    ! be low there; soft servo on, the soft search to radius rc + standoff (SoftSearch), the
    ! signal check: a soft push to ri (PushOn, no settle: only the signal at its stop point
    ! counts) where the signal must be high (else ERR_SC_NOSIGNAL), and the checked soft
    ! back-out to rc + standoff; soft servo off there, in free air; then the one stiff move
    ! inside it, a measuring SearchL \Stop at the Approach speed towards ri (signal low
    ! first): its SearchPoint is the contact point. Touch.first is the push's reading, second
    ! the SearchPoint; the lags are each reading's distance from ri along u.
    LOCAL PROC TouchContact(robtarget pCentre, pos d, scprbargs arg,
        VAR signaldi Contact, INOUT bool Inside, PERS tooldata Tool, PERS wobjdata WObj,
        INOUT scprbtouch Touch)
        VAR robtarget pNear;
        VAR robtarget pInner;
        VAR pos u;

        ! high at the outer point, in free air: stuck
        IF Contact = 1 RAISE ERR_SC_CONTACTHIGH;
        scSoftOn arg.softness;
        pNear := At(pCentre, arg.rc + arg.standoff, d);
        pInner := At(pCentre, arg.ri, d);
        SoftSearch pCentre, d, arg, Tool, WObj;
        PushOn pInner, arg, Tool, WObj, Touch.first \NoSettle;
        IF Contact = 0 RAISE ERR_SC_NOSIGNAL;
        ! held on the way out: Inside becomes FALSE, stiffened where it stands
        scSoftBackOut pNear, Inside, arg.vSearch, arg.tolFree, Tool, WObj;
        Inside := TRUE;
        SoftDeact;
        MeasureOn Contact, pInner, arg.vApproach, Tool, WObj, Touch.second;
        Touch.contact := Touch.second;
        u := Outward(pCentre, d, arg);
        Touch.lagFirst := DotProd(Touch.first - pInner.trans, u);
        Touch.lagSecond := DotProd(Touch.second - pInner.trans, u);
    ENDPROC

    ! A stiff SearchL \Stop on Contact from where the robot stands to Target; the latched
    ! position into Reading. The signal high before the search moves: ERR_SC_CONTACTHIGH;
    ! no edge (the robot at Target): ERR_SC_NOCONTACT.
    LOCAL PROC MeasureOn(VAR signaldi Contact, robtarget Target, speeddata Speed,
        PERS tooldata Tool, PERS wobjdata WObj, INOUT pos Reading)
        VAR robtarget pHit;
        VAR num outcome;

        IF Contact = 1 RAISE ERR_SC_CONTACTHIGH;
        SearchOnce Contact, Target, Speed, Tool, WObj, pHit, outcome;
        IF outcome = SEARCH_HIGH RAISE ERR_SC_CONTACTHIGH;
        IF outcome = SEARCH_NONE RAISE ERR_SC_NOCONTACT;
        Reading := pHit.trans;
    ENDPROC

    ! One SearchL \Stop; Outcome SEARCH_HIT, or SEARCH_NONE (ERR_WHLSEARCH: no edge), or
    ! SEARCH_HIGH (ERR_SIGSUPSEARCH: a controller that refuses a signal already high;
    ! docs/rapid-assumptions.md, z8).
    LOCAL PROC SearchOnce(VAR signaldi Contact, robtarget Target, speeddata Speed,
        PERS tooldata Tool, PERS wobjdata WObj, INOUT robtarget Hit, INOUT num Outcome)
        Outcome := SEARCH_HIT;
        SearchL \Stop, Contact, Hit, Target, Speed, Tool \WObj:=WObj;
    ERROR
        ! the two search outcomes go to MeasureOn as values; anything else goes on
        IF ERRNO = ERR_WHLSEARCH THEN
            Outcome := SEARCH_NONE;
            RETURN;
        ELSEIF ERRNO = ERR_SIGSUPSEARCH THEN
            Outcome := SEARCH_HIGH;
            RETURN;
        ENDIF
        RAISE;
    ENDPROC

    ! The outward unit approach direction of d (tool frame of pCentre) in WObj.
    LOCAL FUNC pos Outward(robtarget pCentre, pos d, scprbargs arg)
        VAR robtarget pOut;
        VAR robtarget pIn;
        VAR pos v;

        pOut := At(pCentre, arg.ro, d);
        pIn := At(pCentre, arg.ri, d);
        v := pOut.trans - pIn.trans;
        RETURN v * (1 / VectMagn(v));
    ENDFUNC

    ! The zero-force point of a touch read at two push depths (docs/api.md, scZeroForce):
    ! ReadA, ReadB the reported positions, InnerA, InnerB the commanded end points of the
    ! two pushes, Approach the outward approach direction (WObj; any length > 0). The servo lag
    ! e = (Read - Inner) . u grows with the force; the reading is extrapolated linearly in e
    ! to e = 0. ERR_SC_BADARG when B is not deeper than A along u (depth <= 0).
    ! ERR_SC_ZFEXTRAP when the lag grew by less than SC_PRB_ZFGAIN of the extra depth, or the
    ! point moves inward from ReadA (the deflection puts the readings inside the contact), or
    ! lies more than SC_PRB_MAXPUSH from ReadA.
    FUNC pos scZeroForce(pos ReadA, pos ReadB, pos InnerA, pos InnerB, pos Approach)
        VAR pos u;
        VAR num depth;
        VAR num gain;
        VAR pos zero;

        scProbeBookErrors;
        IF VectMagn(Approach) = 0 RAISE ERR_SC_BADARG;
        u := Approach * (1 / VectMagn(Approach));
        depth := DotProd(InnerA - InnerB, u);
        IF depth <= 0 RAISE ERR_SC_BADARG;
        gain := DotProd(ReadB - InnerB, u) - DotProd(ReadA - InnerA, u);
        IF gain < SC_PRB_ZFGAIN * depth RAISE ERR_SC_ZFEXTRAP;
        zero := ReadA + (ReadA - ReadB) * (DotProd(ReadA - InnerA, u) / gain);
        IF DotProd(zero - ReadA, u) < -ZF_ROUNDING OR Distance(zero, ReadA) > SC_PRB_MAXPUSH
            RAISE ERR_SC_ZFEXTRAP;
        RETURN zero;
    ENDFUNC

    ! Under soft servo, back out in a straight line to Target (the way the probe came in) and
    ! check that the arm got there within FreeTol (a held move goes on after FREE_MAXTIME);
    ! Soft becomes FALSE. Held on the way out: stiffen slowly where it stands and RAISE
    ! ERR_SC_EARLYCONTACT. Shared with TcpCalib (docs/api.md, soft-servo helpers).
    PROC scSoftBackOut(robtarget Target, INOUT bool Soft, speeddata Speed, num FreeTol,
        PERS tooldata Tool, PERS wobjdata WObj)
        MoveL Target, Speed, fine \Inpos:=scSoftStop(), Tool \WObj:=WObj;
        Soft := FALSE;
        IF Distance(CPos(\Tool:=Tool \WObj:=WObj), Target.trans) > FreeTol THEN
            scSoftStiffen;
            RAISE ERR_SC_EARLYCONTACT;
        ENDIF
    ENDPROC

    ! The error path: back out to Target (scSoftBackOut) if soft servo may be on (Soft: the
    ! probe may rest on what it touched), then stiffen.
    PROC scSoftRetreat(robtarget Target, INOUT bool Soft, speeddata Speed, num FreeTol,
        PERS tooldata Tool, PERS wobjdata WObj)
        IF Soft scSoftBackOut Target, Soft, Speed, FreeTol, Tool, WObj;
        SoftDeact;
    ERROR
        ! the back-out failed: stiffen all the same (slowly, the probe may rest on the
        ! sphere); the error then goes to the system
        scSoftStiffen;
        RAISE;
    ENDPROC

    ! The stop point of every move under soft servo: inpos50 waiting a bounded time for its
    ! in-position criteria, which a probe held by the sphere or an obstacle may never meet:
    ! PUSH_MAXTIME with \Push (the push, always held), else FREE_MAXTIME.
    FUNC stoppointdata scSoftStop(\switch Push)
        VAR stoppointdata sp;

        sp := inpos50;
        sp.inpos.maxtime := FREE_MAXTIME;
        IF Present(Push) sp.inpos.maxtime := PUSH_MAXTIME;
        RETURN sp;
    ENDFUNC

    ! Soft servo on axes 1..6 with the given softness (%).
    PROC scSoftOn(num Softness)
        FOR axis FROM 1 TO 6 DO
            SoftAct axis, Softness \Ramp:=100;
        ENDFOR
    ENDPROC

    ! Soft servo off with the slow ramp STIFF_RAMP, where the probe may rest on something with
    ! its servo reference inside it; commands no motion.
    PROC scSoftStiffen()
        SoftDeact \Ramp:=STIFF_RAMP;
    ENDPROC

    LOCAL PROC CheckArgs(num count, num capacity, scprbargs arg)
        IF count <> Round(count) OR count < 4 OR count > SC_PRB_MAXPTS RAISE ERR_SC_BADARG;
        IF count > capacity RAISE ERR_SC_BADARG;
        IF arg.rc <= 0 OR arg.cap <= 0 OR arg.cap > SC_PRB_MAXCAP RAISE ERR_SC_BADARG;
        IF arg.ri <= 0 OR arg.ri >= arg.rc OR arg.rc - arg.ri > SC_PRB_MAXPUSH
            RAISE ERR_SC_BADARG;
        ! the deeper push of \ZeroForce (riDeep = ri otherwise)
        IF arg.riDeep <= 0 OR arg.rc - arg.riDeep > SC_PRB_MAXPUSH RAISE ERR_SC_BADARG;
        IF arg.standoff <= 0 OR arg.ro <= arg.rc + arg.standoff RAISE ERR_SC_BADARG;
        IF arg.settle < 0 OR arg.softness < 0 OR arg.softness > 100 RAISE ERR_SC_BADARG;
        ! a touch must move the probe further than tolFree from its end point
        IF arg.tolFree <= 0 OR arg.tolFree >= arg.standoff OR arg.tolFree >= arg.rc - arg.ri
            RAISE ERR_SC_BADARG;
    ENDPROC

    LOCAL PROC CheckSpeed(speeddata v)
        IF v.v_tcp <= 0 OR v.v_ori <= 0 RAISE ERR_SC_BADARG;
    ENDPROC
ENDMODULE
