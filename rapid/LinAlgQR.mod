MODULE LinAlgQR(SYSMODULE, NOSTEPIN)
    ! Copyright (c) 2026 the SphereCal contributors; MIT licence (LICENSE in the repository).
    !
    ! SphereCal LinAlgQR: linear least squares min |A x - b| by modified Gram-Schmidt QR.
    !
    ! Public routines (see docs/api.md, section LinAlgQR):
    !   scLsqSolve A, B, Rows, Cols, X [\ResNorm] [\DiagInv]
    !       general problem in the caller's num A{*,*} and B{*} (up to SC_LSQ_MAXROWS x
    !       SC_LSQ_MAXCOLS); dot products accumulated in dnum.
    !   scLsqSolve3 A, B, Rows, X [\Centre] [\ResNorm] [\DiagInv] [\InvRtR] [\MeanA] [\MeanB]
    !       three unknowns, each row of A one pos; about a third of the statements of
    !       scLsqSolve; \Centre solves with the column means removed (a free constant term).
    !   Both work in place: A and B are overwritten (Q and the residual vector), Q^T b is
    !   applied during the orthogonalisation, then R x = Q^T b is back-substituted.
    !   scLsqCoverage(dof)  the coverage factor k2 (Student-t, 95.45 %) of a fit with dof
    !                     degrees of freedom, for the fits' uncertainties (SphereFit, TcpCalib)
    !   scLsqBookErrors   books the errors below in advance
    !   CONST SC_LSQ_MAXROWS (100), SC_LSQ_MAXCOLS (6), SC_LSQ_RANKTOL (1E-5)
    !
    ! Errors RAISEd to the caller (booked on first use):
    !   ERR_SC_RANKDEF  a column is (numerically) a combination of the previous ones: its norm
    !                   after orthogonalisation < SC_LSQ_RANKTOL * its norm before.
    !   ERR_SC_BADARG   Rows/Cols not integers, out of range or larger than the arrays passed,
    !                   InvRtR smaller than 3x3 (checked before A and B are touched).
    !   ERR_SC_REJECTED shared: the operator answered Cancel in an Apply dialog (TcpCalib's
    !                   scTcpApply, WobjCalib's scWobjApply); declared here so that every
    !                   module that asks has it with LinAlgQR alone.

    ! Capacity of scLsqSolve and scLsqSolve3 (rows) and of scLsqSolve (columns).
    CONST num SC_LSQ_MAXROWS := 100;
    CONST num SC_LSQ_MAXCOLS := 6;
    ! Relative rank tolerance (num is float32: exactly dependent columns leave ~1E-6).
    CONST num SC_LSQ_RANKTOL := 1E-5;
    ! The same test on squared norms (the routines compare sums of squares).
    LOCAL CONST num RANKTOL2 := SC_LSQ_RANKTOL * SC_LSQ_RANKTOL;
    ! Student-t quantile t(0.97725, dof) for dof = 1..30 (scLsqCoverage): +/- k2 * sigma
    ! covers what +/- 2 sigma would cover with exactly known sigma (95.45 %).
    LOCAL CONST num T2{30} := [13.9678, 4.5266, 3.3068, 2.8693, 2.6487, 2.5165, 2.4288,
        2.3664, 2.3198, 2.2837, 2.2549, 2.2314, 2.2118, 2.1953, 2.1812, 2.1689, 2.1583,
        2.1489, 2.1405, 2.133, 2.1263, 2.1202, 2.1147, 2.1097, 2.1051, 2.1009, 2.0969,
        2.0933, 2.09, 2.0868];

    VAR errnum ERR_SC_RANKDEF := -1;
    VAR errnum ERR_SC_BADARG := -1;
    VAR errnum ERR_SC_REJECTED := -1;

    ! R of scLsqSolve (upper triangle), Q^T b, and the squared original column norms.
    ! Scratch of one scLsqSolve call (no state is kept between calls).
    LOCAL VAR num lsR{SC_LSQ_MAXCOLS, SC_LSQ_MAXCOLS};
    LOCAL VAR num lsQtb{SC_LSQ_MAXCOLS};
    LOCAL VAR dnum lsNorm2{SC_LSQ_MAXCOLS};

    ! Book the errors of this module when still -1 (docs/rapid-assumptions.md, u).
    PROC scLsqBookErrors()
        IF ERR_SC_RANKDEF = -1 BookErrNo ERR_SC_RANKDEF;
        IF ERR_SC_BADARG = -1 BookErrNo ERR_SC_BADARG;
        IF ERR_SC_REJECTED = -1 BookErrNo ERR_SC_REJECTED;
    ENDPROC

    ! Coverage factor k2 of a least-squares fit with dof (>= 1) degrees of freedom: the
    ! Student-t quantile t(0.97725, dof) (T2), beyond 30 an expansion in 1/dof.
    FUNC num scLsqCoverage(num dof)
        IF dof <= 30 RETURN T2{dof};
        RETURN 2 + 2.5 / dof + 3.0625 / (dof * dof);
    ENDFUNC

    ! General least squares: X{1..Cols} minimises |A x - B| over Rows rows.
    ! On return A{1..Rows,1..Cols} holds Q and B{1..Rows} the residual vector B - A X.
    ! \ResNorm: |B - A X|. \DiagInv: diag((R^T R)^-1) = diag((A^T A)^-1) (Cols values).
    PROC scLsqSolve(INOUT num A{*,*}, INOUT num B{*}, num Rows, num Cols, INOUT num X{*}
        \INOUT num ResNorm \INOUT num DiagInv{*})
        scLsqBookErrors;
        ! integer bounds: the FOR loops below must run a defined number of times
        IF Rows <> Trunc(Rows) OR Cols <> Trunc(Cols) RAISE ERR_SC_BADARG;
        IF Cols < 1 OR Cols > SC_LSQ_MAXCOLS OR Rows < Cols OR Rows > SC_LSQ_MAXROWS
            OR Rows > Dim(A, 1) OR Cols > Dim(A, 2) OR Rows > Dim(B, 1)
            OR Cols > Dim(X, 1) RAISE ERR_SC_BADARG;
        IF Present(DiagInv) THEN
            IF Cols > Dim(DiagInv, 1) RAISE ERR_SC_BADARG;
        ENDIF
        FOR j FROM 1 TO Cols DO
            lsNorm2{j} := ColumnDot(A, Rows, j, j);
        ENDFOR
        FOR k FROM 1 TO Cols DO
            OrthogonaliseColumn A, B, Rows, Cols, k;
        ENDFOR
        BackSubstitute Cols, X;
        IF Present(ResNorm) ResNorm := ResidualNorm(B, Rows);
        IF Present(DiagInv) DiagInvR Cols, DiagInv;
    ENDPROC

    ! Sum over the rows 1..Rows of A{i, j} * A{i, l}, accumulated in dnum.
    LOCAL FUNC dnum ColumnDot(num A{*,*}, num Rows, num j, num l)
        VAR dnum s := 0;

        FOR i FROM 1 TO Rows DO
            s := s + NumToDnum(A{i, j}) * NumToDnum(A{i, l});
        ENDFOR
        RETURN s;
    ENDFUNC

    ! Step k of modified Gram-Schmidt: normalise column k of A (R{k,k}; ERR_SC_RANKDEF if its
    ! norm fell below SC_LSQ_RANKTOL of the original), remove it from the later columns
    ! (R{k,j}) and from B (Q^T b, k).
    LOCAL PROC OrthogonaliseColumn(INOUT num A{*,*}, INOUT num B{*}, num Rows, num Cols,
        num k)
        VAR dnum s;
        VAR num t;
        VAR num rkk;

        s := ColumnDot(A, Rows, k, k);
        IF NOT (s > NumToDnum(RANKTOL2) * lsNorm2{k}) RAISE ERR_SC_RANKDEF;
        rkk := DnumToNum(SqrtDnum(s));
        lsR{k, k} := rkk;
        FOR i FROM 1 TO Rows DO
            A{i, k} := A{i, k} / rkk;
        ENDFOR
        IF k < Cols THEN
            FOR j FROM k + 1 TO Cols DO
                t := DnumToNum(ColumnDot(A, Rows, k, j));
                lsR{k, j} := t;
                FOR i FROM 1 TO Rows DO
                    A{i, j} := A{i, j} - t * A{i, k};
                ENDFOR
            ENDFOR
        ENDIF
        s := 0;
        FOR i FROM 1 TO Rows DO
            s := s + NumToDnum(A{i, k}) * NumToDnum(B{i});
        ENDFOR
        t := DnumToNum(s);
        lsQtb{k} := t;
        FOR i FROM 1 TO Rows DO
            B{i} := B{i} - t * A{i, k};
        ENDFOR
    ENDPROC

    ! Back substitution R X = Q^T b, last row first.
    LOCAL PROC BackSubstitute(num Cols, INOUT num X{*})
        VAR dnum s;

        FOR k FROM Cols TO 1 STEP -1 DO
            s := NumToDnum(lsQtb{k});
            IF k < Cols THEN
                FOR j FROM k + 1 TO Cols DO
                    s := s - NumToDnum(lsR{k, j}) * NumToDnum(X{j});
                ENDFOR
            ENDIF
            X{k} := DnumToNum(s / NumToDnum(lsR{k, k}));
        ENDFOR
    ENDPROC

    ! |B{1..Rows}|, the sum of squares accumulated in dnum.
    LOCAL FUNC num ResidualNorm(num B{*}, num Rows)
        VAR dnum s := 0;

        FOR i FROM 1 TO Rows DO
            s := s + NumToDnum(B{i}) * NumToDnum(B{i});
        ENDFOR
        RETURN DnumToNum(SqrtDnum(s));
    ENDFUNC

    ! diag((R^T R)^-1) = row sums of squares of R^-1, R^-1 found column by column
    ! (the column being built is kept in lsQtb, free after the back substitution).
    LOCAL PROC DiagInvR(num Cols, INOUT num DiagInv{*})
        VAR dnum s;

        FOR j FROM 1 TO Cols DO
            DiagInv{j} := 0;
        ENDFOR
        FOR j FROM 1 TO Cols DO
            ! column j of R^-1: u{j} = 1/R{j,j}, u{i} = -(sum R{i,l} u{l}) / R{i,i}, i < j
            FOR i FROM j TO 1 STEP -1 DO
                IF i = j THEN
                    s := 1;
                ELSE
                    s := 0;
                    FOR l FROM i + 1 TO j DO
                        s := s - NumToDnum(lsR{i, l}) * NumToDnum(lsQtb{l});
                    ENDFOR
                ENDIF
                lsQtb{i} := DnumToNum(s / NumToDnum(lsR{i, i}));
                DiagInv{i} := DiagInv{i} + lsQtb{i} * lsQtb{i};
            ENDFOR
        ENDFOR
    ENDPROC

    ! Least squares with three unknowns, row i of A being the pos A{i} = [a_i1, a_i2, a_i3].
    ! \Centre: the columns of A and B are centred first (min |(A - 1 mA) x - (B - mB)|, i.e.
    ! a constant term is solved for and eliminated); the means are returned in \MeanA, \MeanB.
    ! On return A and B are overwritten (orthogonalised columns; B is the residual vector
    ! only when \ResNorm is asked for). \DiagInv: diag((R^T R)^-1); \InvRtR: the full
    ! (R^T R)^-1 = (A^T A)^-1 (of the centred A with \Centre) into InvRtR{1..3,1..3}.
    ! R = diag(sqrt(sq)) F with F unit upper triangular [1, f1.y, f1.z; 0, 1, f23; 0, 0, 1]
    ! and F x = y.
    PROC scLsqSolve3(INOUT pos A{*}, INOUT num B{*}, num Rows, INOUT pos X \switch Centre
        \INOUT num ResNorm \INOUT pos DiagInv \INOUT num InvRtR{*,*} \INOUT pos MeanA
        \INOUT num MeanB)
        VAR pos s1 := [0, 0, 0];
        VAR num s1b := 0;
        VAR pos ma := [0, 0, 0];
        VAR num mb := 0;
        VAR pos f1;
        VAR num f23;
        VAR pos sq;
        VAR pos y;

        scLsqBookErrors;
        IF Rows <> Trunc(Rows) OR Rows < 3 OR Rows > SC_LSQ_MAXROWS OR Rows > Dim(A, 1)
            OR Rows > Dim(B, 1) RAISE ERR_SC_BADARG;
        IF Present(InvRtR) THEN
            IF Dim(InvRtR, 1) < 3 OR Dim(InvRtR, 2) < 3 RAISE ERR_SC_BADARG;
        ENDIF
        IF Present(Centre) THEN
            CentredSums A, B, Rows, s1, s1b, ma, mb;
        ELSE
            FOR i FROM 1 TO Rows DO
                s1 := s1 + A{i}.x * A{i};
                s1b := s1b + A{i}.x * B{i};
            ENDFOR
        ENDIF
        Orthogonalise3 A, B, Rows, s1, s1b, ma, mb, f1, f23, sq, y;
        X := BackSubstitute3(f1, f23, y);
        IF Present(ResNorm) Residual3 A, B, Rows, y.z, ResNorm;
        IF Present(DiagInv) DiagInv := DiagInverse3(f1, f23, sq);
        IF Present(InvRtR) FullInverse3 f1, f23, sq, InvRtR;
        IF Present(MeanA) MeanA := ma;
        IF Present(MeanB) MeanB := mb;
    ENDPROC

    ! Column 1 sums of scLsqSolve3 \Centre with the means removed: s1 = sum (a_i1 - m_1)
    ! (a_i - m), s1b = sum (a_i1 - m_1)(b_i - mB), and the means ma, mb. The sums of the rows
    ! shifted by the first row keep float32 digits when the columns have a large mean; the
    ! means are removed afterwards exactly.
    LOCAL PROC CentredSums(pos A{*}, num B{*}, num Rows, INOUT pos s1, INOUT num s1b,
        INOUT pos ma, INOUT num mb)
        VAR pos k0;
        VAR num kb;
        VAR pos sa := [0, 0, 0];
        VAR num sb := 0;

        k0 := A{1};
        kb := B{1};
        FOR i FROM 1 TO Rows DO
            s1 := s1 + (A{i}.x - k0.x) * (A{i} - k0);
            s1b := s1b + (A{i}.x - k0.x) * (B{i} - kb);
            sa := sa + (A{i} - k0);
            sb := sb + (B{i} - kb);
        ENDFOR
        sa := (1 / Rows) * sa;
        sb := sb / Rows;
        s1 := s1 - (Rows * sa.x) * sa;
        s1b := s1b - Rows * sa.x * sb;
        ma := k0 + sa;
        mb := kb + sb;
    ENDPROC

    ! Modified Gram-Schmidt on the three columns (centred by ma, mb), with B updated along:
    ! out the factors f1, f23 of F, the squared norms sq of the orthogonalised columns and
    ! y = F x. ERR_SC_RANKDEF when a column's norm falls below SC_LSQ_RANKTOL of its original.
    LOCAL PROC Orthogonalise3(INOUT pos A{*}, INOUT num B{*}, num Rows, pos s1, num s1b,
        pos ma, num mb, INOUT pos f1, INOUT num f23, INOUT pos sq, INOUT pos y)
        VAR pos s2 := [0, 0, 0];
        VAR num s2b := 0;
        VAR num s33 := 0;
        VAR num s3b := 0;

        ! column 1: norm^2 s1.x, R{1,j} / R{1,1} = s1.j / s1.x
        IF NOT (s1.x > 0) RAISE ERR_SC_RANKDEF;
        f1 := (1 / s1.x) * s1;
        f1.x := 1;
        y.x := s1b / s1.x;
        FOR i FROM 1 TO Rows DO
            B{i} := B{i} - mb - y.x * (A{i}.x - ma.x);
            A{i} := A{i} - ma - (A{i}.x - ma.x) * f1;
            s2 := s2 + A{i}.y * A{i};
            s2b := s2b + A{i}.y * B{i};
        ENDFOR
        ! column 2: its norm^2 before was s2.y + R{1,2}^2
        IF NOT (s2.y > RANKTOL2 * (s2.y + s1.y * f1.y)) RAISE ERR_SC_RANKDEF;
        f23 := s2.z / s2.y;
        y.y := s2b / s2.y;
        FOR i FROM 1 TO Rows DO
            B{i} := B{i} - y.y * A{i}.y;
            A{i}.z := A{i}.z - f23 * A{i}.y;
            s33 := s33 + A{i}.z * A{i}.z;
            s3b := s3b + A{i}.z * B{i};
        ENDFOR
        IF NOT (s33 > RANKTOL2 * (s33 + s1.z * f1.z + s2.z * f23)) RAISE ERR_SC_RANKDEF;
        y.z := s3b / s33;
        sq := [s1.x, s2.y, s33];
    ENDPROC

    ! The solution of F x = y, last component first.
    LOCAL FUNC pos BackSubstitute3(pos f1, num f23, pos y)
        VAR pos x;

        x.z := y.z;
        x.y := y.y - f23 * x.z;
        x.x := y.x - f1.y * x.y - f1.z * x.z;
        RETURN x;
    ENDFUNC

    ! Removes the last column from B (B becomes the residual vector); ResNorm := |B|.
    LOCAL PROC Residual3(pos A{*}, INOUT num B{*}, num Rows, num y3, INOUT num ResNorm)
        VAR num rr := 0;

        FOR i FROM 1 TO Rows DO
            B{i} := B{i} - y3 * A{i}.z;
            rr := rr + B{i} * B{i};
        ENDFOR
        ResNorm := Sqrt(rr);
    ENDPROC

    ! diag((R^T R)^-1) of (R^T R)^-1 = G diag(1/sq) G^T, G = F^-1 = [1,-f12,g13; 0,1,-f23;
    ! 0,0,1].
    LOCAL FUNC pos DiagInverse3(pos f1, num f23, pos sq)
        VAR num g13;

        g13 := f1.y * f23 - f1.z;
        RETURN [1 / sq.x + f1.y * f1.y / sq.y + g13 * g13 / sq.z, 1 / sq.y + f23 * f23 / sq.z,
            1 / sq.z];
    ENDFUNC

    ! The full (R^T R)^-1 (see DiagInverse3) into Inv{1..3,1..3} (checked by scLsqSolve3).
    LOCAL PROC FullInverse3(pos f1, num f23, pos sq, INOUT num Inv{*,*})
        VAR num g13;
        VAR pos d;

        g13 := f1.y * f23 - f1.z;
        d := DiagInverse3(f1, f23, sq);
        Inv{1, 1} := d.x;
        Inv{2, 2} := d.y;
        Inv{3, 3} := d.z;
        Inv{1, 2} := g13 * (-f23) / sq.z - f1.y / sq.y;
        Inv{1, 3} := g13 / sq.z;
        Inv{2, 3} := (-f23) / sq.z;
        Inv{2, 1} := Inv{1, 2};
        Inv{3, 1} := Inv{1, 3};
        Inv{3, 2} := Inv{2, 3};
    ENDPROC
ENDMODULE
