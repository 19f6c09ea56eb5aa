# Prints the hand-computed values models_test.cpp and dyna_mg_test.cpp compare with (plain Python).
import math
def phi(x):  # 2 BFs, mu=-1,1, sigma=1 (1-D)
    p1 = 1/(1+math.exp(2*x)); return [p1, 1-p1]
# MixFS algorithm 4, two updates, alpha 0.5
A=0.0; B=[0.0,0.0]; d=0.0; dF=[[0.0,0.0],[0.0,0.0]]; al=0.5
for (x,xn) in [(0.2,0.6),(-0.5,-0.1)]:
    ph=phi(x)
    xt = x + A*x + B[0]*ph[0]+B[1]*ph[1] + d
    pt = [dF[r][0]*ph[0]+dF[r][1]*ph[1] + phi(xt)[r] for r in range(2)]
    e = xn - xt
    A += al*e*x; B=[B[k]+al*e*ph[k] for k in range(2)]; d += al*e
    pn = phi(xn)
    dF=[[dF[r][c] + al*(pn[r]-pt[r])*ph[c] for c in range(2)] for r in range(2)]
print("A", repr(A)); print("B", [repr(v) for v in B]); print("d", repr(d)); print("dF", [[repr(v) for v in r] for r in dF])
# predict at x=0.3
x=0.3; ph=phi(x); xt=x+A*x+B[0]*ph[0]+B[1]*ph[1]+d
pr=[dF[r][0]*ph[0]+dF[r][1]*ph[1]+phi(xt)[r] for r in range(2)]
print("predict", [repr(v) for v in pr])
# eq 5.6 columns
mu=[-1,1]
F=[[0,0],[0,0]]
for i in range(2):
    xi = mu[i] + A*mu[i] + B[i] + d
    pp = phi(xi)
    for j in range(2): F[j][i] = dF[j][i] + pp[j]
print("F raw", [[repr(v) for v in r] for r in F])
def cons(F):
    F=[[min(max(v,0),1) for v in r] for r in F]
    for i in range(2):
        s=F[0][i]+F[1][i]
        if s>1:
            for j in range(2): F[j][i]/=s
    return F
print("F cons", [[repr(v) for v in r] for r in cons(F)])
# Simple model, alpha 0.5, from 0, updates with phi(0.2)->phi(0.6), phi(-0.5)->phi(-0.1)
S=[[0.0,0.0],[0.0,0.0]]
for (x,xn) in [(0.2,0.6),(-0.5,-0.1)]:
    ph=phi(x); pn=phi(xn)
    pr=[S[r][0]*ph[0]+S[r][1]*ph[1] for r in range(2)]
    S=[[S[r][c]+al*(pn[r]-pr[r])*ph[c] for c in range(2)] for r in range(2)]
print("Simple", [[repr(v) for v in r] for r in S])
# reward sources: 3 sources, 2 BFs: least squares
src=[(-0.8,1.0),(0.1,-0.5),(0.9,0.25)]
P=[phi(x) for x,_ in src]; R=[r for _,r in src]
# normal eq
a11=sum(p[0]*p[0] for p in P); a12=sum(p[0]*p[1] for p in P); a22=sum(p[1]*p[1] for p in P)
r1=sum(p[0]*r for p,r in zip(P,R)); r2=sum(p[1]*r for p,r in zip(P,R))
det=a11*a22-a12*a12
b1=(a22*r1-a12*r2)/det; b2=(a11*r2-a12*r1)/det
print("b3", repr(b1), repr(b2))
# one source: min norm
p=phi(0.5); r=2.0; n=p[0]**2+p[1]**2
print("b1", repr(p[0]*r/n), repr(p[1]*r/n))
F=[[[0.1,0.5,0.0],[0.6,0.2,0.4],[0.3,0.3,0.6]],[[0.2,0.35,0.9],[0.7,0.1,0.05],[0.1,0.55,0.05]]]
th=[[0.1,-0.2,0.3],[0.0,0.4,-0.1]]; b=[[0.05,0,1],[0,-0.1,0.2]]
g=0.9; al=0.1; th2=0.3
def pred(i):
    out=[]
    for j in range(3):
        if j==i: continue
        best=0; bf=F[0][i][j]
        for a in range(1,2):
            if F[a][i][j]>bf: bf=F[a][i][j]; best=a
        if bf>th2: out.append((j,best))
    return out
print([pred(i) for i in range(3)])
q={1:abs(0.5*0.7)}
for _ in range(2):
    i=max(sorted(q), key=lambda k:q[k]); del q[i]
    for j,a in pred(i):
        col=[F[a][r][j] for r in range(3)]
        nxt=max(sum(th[c][r]*col[r] for r in range(3)) for c in range(2))
        dl=b[a][j]+g*nxt-th[a][j]
        th[a][j]+=al*dl
        p=abs(dl*F[a][i][j]); q[j]=max(q.get(j,-1),p)
print([[repr(v) for v in t] for t in th]); print({k:repr(v) for k,v in q.items()})
